#include "host/grid_maps/cl_grid_cells.hpp"

#include <numbers>
#include <string>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg {
namespace {

// Uploads `host` into `buffer`, grown to hold it (never empty: OpenCL has no
// buffers of 0 bytes).
template <typename T>
void upload(cl::DeviceContext& context, const std::vector<T>& host, cl::Buffer<T>& buffer) {
  if (buffer.size() < std::max<std::size_t>(host.size(), 1))
    buffer = cl::Buffer<T>(context, std::max<std::size_t>(host.size(), 1), CL_MEM_READ_ONLY);
  if (!host.empty()) buffer.write(host.data(), host.size());
}

void check_patches(const MappedPatches& patches) {
  const int count = patches.num_patches();
  if (count < 0 || patches.face_offsets.size() != patches.vertex_offsets.size() || patches.vertex_offsets[0] != 0 ||
      patches.face_offsets[0] != 0)
    throw Error("mapped patches: vertex and face offsets must both start at 0 and have #patches + 1 entries");
  if (patches.uv.size() != patches.mesh_vertex.size() * 2 ||
      static_cast<std::size_t>(patches.vertex_offsets.back()) != patches.mesh_vertex.size() ||
      static_cast<std::size_t>(patches.face_offsets.back()) * 3 != patches.faces.size())
    throw Error("mapped patches: uv, mesh_vertex and faces disagree with the offsets' totals");
  for (int p = 0; p < count; ++p) {
    const int vertices = patches.vertex_offsets[p + 1] - patches.vertex_offsets[p];
    if (vertices < 0 || patches.face_offsets[p + 1] < patches.face_offsets[p])
      throw Error("mapped patches: offsets of patch " + std::to_string(p) + " decrease");
    for (int i = patches.face_offsets[p] * 3; i < patches.face_offsets[p + 1] * 3; ++i) {
      if (patches.faces[i] < 0 || patches.faces[i] >= vertices)
        throw Error("mapped patches: face " + std::to_string(i / 3) + " of patch " + std::to_string(p) +
                    " names vertex " + std::to_string(patches.faces[i]) + " of its " + std::to_string(vertices));
    }
  }
}

}  // namespace

void MappedPatches::append(const PlanarMap& map, const VertexData<int>& mesh_vertices) {
  const std::size_t vertices = map.uv.size();
  if (mesh_vertices.size() != vertices)
    throw Error("mapped patches: " + std::to_string(vertices) + " mapped vertices but " +
                std::to_string(mesh_vertices.size()) + " mesh vertices");
  for (std::size_t i = 0; i < vertices; ++i) {
    uv.push_back(map.uv[static_cast<int>(i)].x());
    uv.push_back(map.uv[static_cast<int>(i)].y());
    mesh_vertex.push_back(mesh_vertices[static_cast<int>(i)]);
  }
  for (Eigen::Index f = 0; f < map.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) faces.push_back(map.faces(f, k));
  vertex_offsets.push_back(static_cast<std::int32_t>(mesh_vertex.size()));
  face_offsets.push_back(static_cast<std::int32_t>(faces.size() / 3));
}

ClGridCells::ClGridCells(cl::DeviceContext& context, GridOptions options) : context_(&context), options_(options) {
  const std::string extensions = PATCHSEG_CL_CHECK(context.device().getInfo<CL_DEVICE_EXTENSIONS>());
  if (extensions.find("cl_khr_fp64") == std::string::npos)
    throw DeviceError("grid cells on the device need double precision (cl_khr_fp64), which device \"" +
                      context.info().name + "\" lacks");
  if (options_.resolution <= 0) throw Error("grid cells: resolution must be positive");
  kernel_ = context.kernel("raster/raster_cells.cl", "raster_cells");
}

void ClGridCells::rasterize(const MappedPatches& patches, cl::Buffer<std::int32_t>& cell_vertices,
                            cl::Buffer<float>& cell_weights) {
  check_patches(patches);
  const std::size_t cells = static_cast<std::size_t>(options_.resolution) * options_.resolution;
  const std::size_t corners = std::max<std::size_t>(cells * patches.num_patches() * 3, 1);
  if (cell_vertices.size() < corners) cell_vertices = cl::Buffer<std::int32_t>(*context_, corners);
  if (cell_weights.size() < corners) cell_weights = cl::Buffer<float>(*context_, corners);
  if (patches.num_patches() == 0) return;
  upload(*context_, patches.uv, d_uv_);
  upload(*context_, patches.mesh_vertex, d_mesh_vertex_);
  upload(*context_, patches.faces, d_faces_);
  upload(*context_, patches.vertex_offsets, d_vertex_offsets_);
  upload(*context_, patches.face_offsets, d_face_offsets_);
  cl::set_args(kernel_, d_uv_.handle(), d_mesh_vertex_.handle(), d_faces_.handle(), d_vertex_offsets_.handle(),
               d_face_offsets_.handle(), options_.resolution, 1.0 / std::numbers::sqrt2, options_.inside_tolerance,
               cell_vertices.handle(), cell_weights.handle());
  PATCHSEG_CL_CHECK(context_->queue().enqueueNDRangeKernel(
      kernel_, ::cl::NullRange, ::cl::NDRange(cells, static_cast<std::size_t>(patches.num_patches())),
      ::cl::NullRange));
}

void ClGridCells::rasterize_descriptors(const MappedPatches& patches, ClRasterizer& raster, cl::Buffer<float>& out) {
  for (const std::int32_t v : patches.mesh_vertex) {
    if (v < 0 || v >= raster.num_vertices())
      throw Error("mapped patches: mesh vertex " + std::to_string(v) + " outside the descriptors' " +
                  std::to_string(raster.num_vertices()) + " vertices");
  }
  rasterize(patches, d_cell_vertices_, d_cell_weights_);
  raster.interpolate_cells(d_cell_vertices_, d_cell_weights_, patches.num_patches(), options_.resolution, out);
}

GridMaps ClGridCells::rasterize(const MappedPatches& patches) {
  GridMaps maps = make_empty_grid_maps(patches.num_patches(), options_.resolution);
  cl::Buffer<std::int32_t> vertices;
  cl::Buffer<float> weights;
  rasterize(patches, vertices, weights);
  if (maps.cell_vertices.empty()) return maps;
  vertices.read(maps.cell_vertices.data(), maps.cell_vertices.size());
  weights.read(maps.cell_weights.data(), maps.cell_weights.size());
  return maps;
}

}  // namespace patchseg
