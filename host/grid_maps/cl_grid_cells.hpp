#pragma once
// The grid cells of many mapped patches on the OpenCL device, in one launch
// per chunk (kernels/raster/raster_cells.cl): for each cell centre of each
// patch's R x R grid, the lowest-index mapped triangle containing it and its
// barycentric weights, bit-equal to rasterize_grid_cells
// (host/grid_maps/grid_map_builder.hpp), the host rasterizer. The device
// needs cl_khr_fp64 (the host's double arithmetic).
//
// Then either read back as GridMaps, or interpolated on the device straight
// into the network input (rasterize_descriptors), the cells never leaving
// the device. Each work-item tests the patch's faces in order, with none of
// the host's bounding-box culling: on PoCL's CPU device (2 cores) the cells
// and interpolation of a 752-vertex mesh's grids took 1.17 s against 0.37 s
// for the host's cells uploaded and interpolated (bench_raster, mode cells),
// so the pipeline keeps the host rasterizer and the cache its cells by
// default; `segment --raster device` reads this class's cells back instead
// (compute_grid_maps in host/grid_maps/patch_grid_builder.hpp).

#include <cstdint>
#include <vector>

#include "host/cl/buffer.hpp"
#include "host/cl/device_context.hpp"
#include "host/grid_maps/grid_map_builder.hpp"
#include "host/raster/cl_raster.hpp"

namespace patchseg {

// Mapped patches in CSR form: patch p's vertices are vertex_offsets[p] ..
// vertex_offsets[p + 1] - 1, its faces face_offsets[p] .. face_offsets[p + 1] - 1.
struct MappedPatches {
  std::vector<double> uv;                       // #patch vertices x 2: the aligned disk coordinates
  std::vector<std::int32_t> mesh_vertex;        // #patch vertices: the mesh vertex of each
  std::vector<std::int32_t> faces;              // #patch faces x 3: indices into the patch's own vertices
  std::vector<std::int32_t> vertex_offsets{0};  // #patches + 1
  std::vector<std::int32_t> face_offsets{0};    // #patches + 1

  int num_patches() const { return static_cast<int>(vertex_offsets.size()) - 1; }
  // Adds one patch: its map and the mesh vertex of each map vertex.
  void append(const PlanarMap& map, const VertexData<int>& mesh_vertex);
};

class ClGridCells {
 public:
  // Throws DeviceError when the device lacks cl_khr_fp64.
  explicit ClGridCells(cl::DeviceContext& context, GridOptions options = {});
  const GridOptions& options() const { return options_; }

  // Checks `patches` (offsets increasing, face indices inside their patch)
  // and fills the device buffers with #patches x R x R x 3 corners and
  // weights (GridMaps' layout), resized when smaller. Throws patchseg::Error
  // on inconsistent patches.
  void rasterize(const MappedPatches& patches, cl::Buffer<std::int32_t>& cell_vertices,
                 cl::Buffer<float>& cell_weights);
  // The same, read back: GridMaps of #patches grids (center_vertex -1).
  GridMaps rasterize(const MappedPatches& patches);
  // The cells, then the descriptors set on `raster` interpolated at them into
  // the first #patches x C x R x R floats of `out` (ClRasterizer's layout),
  // the cells staying on the device. Throws patchseg::Error when a patch
  // names a mesh vertex outside the descriptors.
  void rasterize_descriptors(const MappedPatches& patches, ClRasterizer& raster, cl::Buffer<float>& out);

 private:
  cl::DeviceContext* context_;
  GridOptions options_;
  ::cl::Kernel kernel_;
  cl::Buffer<double> d_uv_;
  cl::Buffer<std::int32_t> d_mesh_vertex_, d_faces_, d_vertex_offsets_, d_face_offsets_;
  cl::Buffer<std::int32_t> d_cell_vertices_;  // rasterize_descriptors' cells
  cl::Buffer<float> d_cell_weights_;
};

}  // namespace patchseg
