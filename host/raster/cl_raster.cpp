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
    throw Error("grid maps: cell_vertices has " + std::to_string(maps.cell_vertices.size()) + " and cell_weights " +
                std::to_string(maps.cell_weights.size()) +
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
                    std::to_string(cell % maps.cells_per_grid()) + " has vertex index " + std::to_string(v[k]) +
                    " (mesh has " + std::to_string(num_vertices) + " vertices; empty cells are -1 -1 -1)");
      }
    }
  }
}

ClRasterizer::ClRasterizer(cl::DeviceContext& context, ClRasterOptions options)
    : context_(&context), options_(options), kernel_(context.kernel("raster/raster_grid.cl", "raster_grid")) {}

bool ClRasterizer::exact() const {
  const std::string extensions = PATCHSEG_CL_CHECK(context_->device().getInfo<CL_DEVICE_EXTENSIONS>());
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
  grids = std::min<std::size_t>(
      grids, static_cast<std::size_t>(std::numeric_limits<int>::max()) / (cells * std::max(channels, 3)));
  if (grids == 0) {
    throw DeviceError("one grid of " + std::to_string(output_bytes + map_bytes) +
                      " bytes does not fit the chunk limit of " + std::to_string(limit) + " bytes on device \"" +
                      context_->info().name + "\"");
  }
  return static_cast<int>(grids);
}

void ClRasterizer::rasterize(const GridMaps& maps, const Eigen::Ref<const RasterDescriptors>& descriptors,
                             std::vector<float>& out) {
  if (descriptors.outerStride() != descriptors.cols()) {  // a strided view: make it dense
    const RasterDescriptors dense = descriptors;
    rasterize(maps, std::span<const float>(dense.data(), dense.size()), static_cast<int>(dense.cols()), out);
    return;
  }
  rasterize(maps, std::span<const float>(descriptors.data(), descriptors.size()), static_cast<int>(descriptors.cols()),
            out);
}

void ClRasterizer::set_descriptors(std::span<const float> descriptors, int channels) {
  if (channels <= 0 || descriptors.size() % static_cast<std::size_t>(channels) != 0) {
    throw Error("rasterizing: descriptor matrix of " + std::to_string(descriptors.size()) + " values is not #V x " +
                std::to_string(channels));
  }
  channels_ = channels;
  num_vertices_ = static_cast<int>(descriptors.size() / channels);
  d_descriptors_ = cl::Buffer<float>(*context_, descriptors.size(), CL_MEM_READ_ONLY);
  d_descriptors_.write(descriptors.data(), descriptors.size());
}

void ClRasterizer::reserve_maps(std::size_t grids, std::size_t cells) {
  const std::size_t values = grids * cells * 3;
  if (d_vertices_.size() < values) {
    d_vertices_ = cl::Buffer<std::int32_t>(*context_, values, CL_MEM_READ_ONLY);
    d_weights_ = cl::Buffer<float>(*context_, values, CL_MEM_READ_ONLY);
  }
}

int ClRasterizer::prepare_chunks(const GridMaps& maps) {
  validate_grid_maps(maps, num_vertices_);
  last_chunks_ = 0;
  if (maps.num_grids == 0) return 0;
  const int chunk = std::min(maps.num_grids, grids_per_chunk(maps.resolution, channels_, d_descriptors_.bytes()));
  reserve_maps(chunk, maps.cells_per_grid());
  return chunk;
}

void ClRasterizer::launch(const GridMaps& maps, int first, int count, cl::Buffer<float>& out, std::size_t out_offset) {
  const std::size_t cells = maps.cells_per_grid();
  const std::size_t map_offset = static_cast<std::size_t>(first) * cells * 3;
  d_vertices_.write(maps.cell_vertices.data() + map_offset, count * cells * 3);
  d_weights_.write(maps.cell_weights.data() + map_offset, count * cells * 3);
  PATCHSEG_CL_CHECK(kernel_.setArg(0, d_descriptors_.handle()));
  PATCHSEG_CL_CHECK(kernel_.setArg(1, channels_));
  PATCHSEG_CL_CHECK(kernel_.setArg(2, d_vertices_.handle()));
  PATCHSEG_CL_CHECK(kernel_.setArg(3, d_weights_.handle()));
  PATCHSEG_CL_CHECK(kernel_.setArg(4, static_cast<int>(cells)));
  PATCHSEG_CL_CHECK(kernel_.setArg(5, out.handle()));
  PATCHSEG_CL_CHECK(kernel_.setArg(6, static_cast<cl_ulong>(out_offset)));
  PATCHSEG_CL_CHECK(
      context_->queue().enqueueNDRangeKernel(kernel_, ::cl::NullRange, ::cl::NDRange(cells, count), ::cl::NullRange));
  ++last_chunks_;
}

void ClRasterizer::interpolate_cells(const cl::Buffer<std::int32_t>& cell_vertices,
                                     const cl::Buffer<float>& cell_weights, int grids, int resolution,
                                     cl::Buffer<float>& out) {
  if (channels_ == 0) throw Error("cells interpolated before any descriptors were set");
  const std::size_t cells = static_cast<std::size_t>(resolution) * resolution;
  const std::size_t corners = static_cast<std::size_t>(grids) * cells * 3;
  if (resolution <= 0 || grids < 0 || cell_vertices.size() < corners || cell_weights.size() < corners)
    throw Error("interpolating cells: buffers of " + std::to_string(cell_vertices.size()) + " corners for " +
                std::to_string(grids) + " grids of " + std::to_string(resolution) + " x " + std::to_string(resolution));
  const std::size_t total = static_cast<std::size_t>(grids) * channels_ * cells;
  if (out.size() < std::max<std::size_t>(total, 1)) out = cl::Buffer<float>(*context_, std::max<std::size_t>(total, 1));
  if (grids == 0) return;
  cl::set_args(kernel_, d_descriptors_.handle(), channels_, cell_vertices.handle(), cell_weights.handle(),
               static_cast<int>(cells), out.handle(), static_cast<cl_ulong>(0));
  PATCHSEG_CL_CHECK(context_->queue().enqueueNDRangeKernel(
      kernel_, ::cl::NullRange, ::cl::NDRange(cells, static_cast<std::size_t>(grids)), ::cl::NullRange));
}

void ClRasterizer::rasterize_batch(const GridMaps& maps, cl::Buffer<float>& out) {
  if (channels_ == 0) throw Error("a batch rasterized before any descriptors were set");
  const std::size_t per_grid = static_cast<std::size_t>(channels_) * maps.cells_per_grid();
  const std::size_t total = static_cast<std::size_t>(maps.num_grids) * per_grid;
  if (out.size() < total) out = cl::Buffer<float>(*context_, total);
  const int chunk = prepare_chunks(maps);
  for (int first = 0; first < maps.num_grids; first += chunk) {
    launch(maps, first, std::min(chunk, maps.num_grids - first), out, first * per_grid);
  }
}

void ClRasterizer::rasterize(const GridMaps& maps, std::span<const float> descriptors, int channels,
                             std::vector<float>& out) {
  set_descriptors(descriptors, channels);
  const std::size_t per_grid = static_cast<std::size_t>(channels) * maps.cells_per_grid();
  out.assign(static_cast<std::size_t>(maps.num_grids) * per_grid, 0.0f);
  const int chunk = prepare_chunks(maps);
  if (chunk == 0) return;
  // One chunk of output on the device at a time, read back after each launch.
  cl::Buffer<float> d_out(*context_, chunk * per_grid, CL_MEM_WRITE_ONLY);
  for (int first = 0; first < maps.num_grids; first += chunk) {
    const int count = std::min(chunk, maps.num_grids - first);
    launch(maps, first, count, d_out, 0);
    d_out.read(out.data() + first * per_grid, count * per_grid);
  }
}

std::vector<float> ClRasterizer::rasterize(const GridMaps& maps,
                                           const Eigen::Ref<const RasterDescriptors>& descriptors) {
  std::vector<float> out;
  rasterize(maps, descriptors, out);
  return out;
}

}  // namespace patchseg
