#include "host/raster/cl_raster.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "host/cl/buffer.hpp"
#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg {

void validate_grid_maps(const GridMaps& maps, int num_vertices) {
  if (maps.resolution <= 0) throw Error("grid maps: resolution must be positive");
  if (maps.num_grids < 0) throw Error("grid maps: negative number of grids");
  const std::size_t expected = static_cast<std::size_t>(maps.num_grids) * maps.cells_per_grid() * 3;
  if (maps.cell_vertices.size() != expected || maps.cell_weights.size() != expected) {
    throw Error("grid maps: cell_vertices has " + std::to_string(maps.cell_vertices.size()) +
                " and cell_weights " + std::to_string(maps.cell_weights.size()) +
                " entries, expected N x R x R x 3 = " + std::to_string(expected));
  }
  for (std::size_t corner = 0; corner < expected; corner += 3) {
    const std::int32_t* v = &maps.cell_vertices[corner];
    const bool empty = v[0] < 0;
    for (int k = 0; k < 3; ++k) {
      const bool bad = empty ? v[k] != -1 : (v[k] < 0 || v[k] >= num_vertices);
      if (bad) {
        const std::size_t cell = corner / 3;
        throw Error("grid maps: grid " + std::to_string(cell / maps.cells_per_grid()) + " cell " +
                    std::to_string(cell % maps.cells_per_grid()) + " has vertex index " +
                    std::to_string(v[k]) + " (mesh has " + std::to_string(num_vertices) +
                    " vertices; empty cells are -1 -1 -1)");
      }
    }
  }
}

ClRasterizer::ClRasterizer(cl::DeviceContext& context, ClRasterOptions options)
    : context_(&context), options_(options) {}

bool ClRasterizer::exact() const {
  const std::string extensions =
      PATCHSEG_CL_CHECK(context_->device().getInfo<CL_DEVICE_EXTENSIONS>());
  return extensions.find("cl_khr_fp64") != std::string::npos;
}

int ClRasterizer::grids_per_chunk(int resolution, int channels, std::size_t descriptor_bytes) const {
  const std::size_t cells = static_cast<std::size_t>(resolution) * resolution;
  const std::size_t output_bytes = cells * channels * sizeof(float);
  const std::size_t map_bytes = cells * 3 * (sizeof(std::int32_t) + sizeof(float));
  std::size_t limit = options_.max_chunk_bytes;
  if (limit == 0) {
    const auto& info = context_->info();
    const std::size_t half_global = info.global_mem_bytes / 2;
    const std::size_t free_global = half_global > descriptor_bytes ? half_global - descriptor_bytes : 0;
    limit = std::min<std::size_t>(info.max_alloc_bytes, free_global);
  }
  // Each buffer of the chunk must also fit one allocation, and indices fit an int.
  std::size_t grids = limit / (output_bytes + map_bytes);
  grids = std::min<std::size_t>(grids, context_->info().max_alloc_bytes / output_bytes);
  grids = std::min<std::size_t>(grids, static_cast<std::size_t>(std::numeric_limits<int>::max()) /
                                           (cells * std::max(channels, 3)));
  if (grids == 0) {
    throw DeviceError("one grid of " + std::to_string(output_bytes + map_bytes) +
                      " bytes does not fit the chunk limit of " + std::to_string(limit) +
                      " bytes on device \"" + context_->info().name + "\"");
  }
  return static_cast<int>(grids);
}

void ClRasterizer::rasterize(const GridMaps& maps,
                             const Eigen::Ref<const RasterDescriptors>& descriptors,
                             std::vector<float>& out) {
  if (descriptors.outerStride() != descriptors.cols()) {  // a strided view: make it dense
    const RasterDescriptors dense = descriptors;
    rasterize(maps, std::span<const float>(dense.data(), dense.size()),
              static_cast<int>(dense.cols()), out);
    return;
  }
  rasterize(maps, std::span<const float>(descriptors.data(), descriptors.size()),
            static_cast<int>(descriptors.cols()), out);
}

void ClRasterizer::rasterize(const GridMaps& maps, std::span<const float> descriptors,
                             int channels, std::vector<float>& out) {
  if (channels <= 0 || descriptors.size() % static_cast<std::size_t>(channels) != 0) {
    throw Error("rasterize: descriptor matrix of " + std::to_string(descriptors.size()) +
                " values is not #V x " + std::to_string(channels));
  }
  const int num_vertices = static_cast<int>(descriptors.size() / channels);
  validate_grid_maps(maps, num_vertices);
  const std::size_t cells = maps.cells_per_grid();
  out.assign(static_cast<std::size_t>(maps.num_grids) * channels * cells, 0.0f);
  last_chunks_ = 0;
  if (maps.num_grids == 0) return;

  cl::DeviceContext& ctx = *context_;
  cl::Buffer<float> d_descriptors(ctx, static_cast<std::size_t>(num_vertices) * channels,
                                  CL_MEM_READ_ONLY);
  d_descriptors.write(descriptors.data(), d_descriptors.size());
  const int chunk = std::min(maps.num_grids, grids_per_chunk(maps.resolution, channels,
                                                             d_descriptors.bytes()));
  cl::Buffer<std::int32_t> d_vertices(ctx, chunk * cells * 3, CL_MEM_READ_ONLY);
  cl::Buffer<float> d_weights(ctx, chunk * cells * 3, CL_MEM_READ_ONLY);
  cl::Buffer<float> d_out(ctx, chunk * cells * channels, CL_MEM_WRITE_ONLY);
  ::cl::Kernel kernel = ctx.kernel("raster/raster_grid.cl", "raster_grid");
  PATCHSEG_CL_CHECK(kernel.setArg(0, d_descriptors.handle()));
  PATCHSEG_CL_CHECK(kernel.setArg(1, channels));
  PATCHSEG_CL_CHECK(kernel.setArg(2, d_vertices.handle()));
  PATCHSEG_CL_CHECK(kernel.setArg(3, d_weights.handle()));
  PATCHSEG_CL_CHECK(kernel.setArg(4, static_cast<int>(cells)));
  PATCHSEG_CL_CHECK(kernel.setArg(5, d_out.handle()));
  for (int first = 0; first < maps.num_grids; first += chunk) {
    const int count = std::min(chunk, maps.num_grids - first);
    const std::size_t map_offset = static_cast<std::size_t>(first) * cells * 3;
    d_vertices.write(maps.cell_vertices.data() + map_offset, count * cells * 3);
    d_weights.write(maps.cell_weights.data() + map_offset, count * cells * 3);
    PATCHSEG_CL_CHECK(ctx.queue().enqueueNDRangeKernel(
        kernel, ::cl::NullRange, ::cl::NDRange(cells, channels, count), ::cl::NullRange));
    d_out.read(out.data() + static_cast<std::size_t>(first) * channels * cells,
               count * cells * channels);
    ++last_chunks_;
  }
}

std::vector<float> ClRasterizer::rasterize(const GridMaps& maps,
                                           const Eigen::Ref<const RasterDescriptors>& descriptors) {
  std::vector<float> out;
  rasterize(maps, descriptors, out);
  return out;
}

}  // namespace patchseg
