#pragma once
// The OpenCL rasterizer: turns GridMaps and per-vertex descriptors into the
// network input for all grids in one launch per chunk (kernels/raster/raster_grid.cl).
//
// Output: N x C x R x R floats, row-major (grid, channel, row, column), where
// cell (r, c) of grid g and channel ch is
//   float(w0 * D(v0, ch) + w1 * D(v1, ch) + w2 * D(v2, ch))
// for the cell's triangle corners v0 v1 v2 and weights w0 w1 w2 from GridMaps,
// and 0 for an empty cell (v0 = -1). On devices with cl_khr_fp64 the sum is
// accumulated in double in corner order, exactly as reference_raster does, so
// the two are bit-equal; elsewhere it runs in float (within 1e-6 relative).

#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <vector>

#include "host/cl/buffer.hpp"
#include "host/cl/device_context.hpp"
#include "host/raster/grid_map.hpp"

namespace patchseg {

// #V by C, row-major: row v holds vertex v's C descriptor channels.
using RasterDescriptors = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct ClRasterOptions {
  // Largest device footprint of one chunk (its grid maps plus its output), in
  // bytes. 0 (default): the smaller of CL_DEVICE_MAX_MEM_ALLOC_SIZE and half of
  // CL_DEVICE_GLOBAL_MEM_SIZE less the descriptor matrix. Grids are processed
  // in as few chunks as fit.
  std::size_t max_chunk_bytes = 0;
};

class ClRasterizer {
 public:
  explicit ClRasterizer(cl::DeviceContext& context, ClRasterOptions options = {});

  // Checks the maps (sizes N*R*R*3, indices in [0, #V) or an all -1 empty
  // cell) and fills `out` (N x C x R x R, resized). Throws
  // patchseg::Error on inconsistent maps, DeviceError on device failures or
  // when the descriptor matrix alone exceeds the device's allocation limit.
  // descriptors: #V x C floats, row-major (vertex, channel), as for
  // reference_raster.
  void rasterize(const GridMaps& maps, std::span<const float> descriptors, int channels, std::vector<float>& out);
  void rasterize(const GridMaps& maps, const Eigen::Ref<const RasterDescriptors>& descriptors, std::vector<float>& out);
  std::vector<float> rasterize(const GridMaps& maps, const Eigen::Ref<const RasterDescriptors>& descriptors);

  // Batch use (the trainer's sample sources): the descriptor matrix stays on
  // the device and each batch of grids is rasterized straight into a device
  // buffer. set_descriptors uploads #V x C floats; rasterize_batch checks
  // `maps` against them and fills the first N x C x R x R floats of `out`
  // (resized when smaller) in one launch per chunk.
  void set_descriptors(std::span<const float> descriptors, int channels);
  void rasterize_batch(const GridMaps& maps, cl::Buffer<float>& out);

  // Interpolates the descriptors (set_descriptors) at `grids` grids of
  // R x R cells already on the device, in GridMaps' layout, into the first
  // grids x C x R x R floats of `out` (resized when smaller), in one launch.
  // The cells are not read back to be checked: their vertices must be -1
  // (empty) or below num_vertices() (ClGridCells checks its patches').
  void interpolate_cells(const cl::Buffer<std::int32_t>& cell_vertices, const cl::Buffer<float>& cell_weights,
                         int grids, int resolution, cl::Buffer<float>& out);
  int num_vertices() const { return num_vertices_; }

  // Grids per launch for C channels at resolution R under the options.
  int grids_per_chunk(int resolution, int channels, std::size_t descriptor_bytes) const;
  // Number of launches the last rasterize call used.
  int last_chunk_count() const { return last_chunks_; }
  // Whether the device accumulates in double (cl_khr_fp64): bit-equal to
  // reference_raster when true.
  bool exact() const;

 private:
  // Checks `maps` against the descriptors and sizes the map buffers; returns
  // the grids per launch (0 for no grids).
  int prepare_chunks(const GridMaps& maps);
  // Uploads the maps of grids first .. first + count - 1 and launches the
  // kernel over them, writing from element `out_offset` of `out`.
  void launch(const GridMaps& maps, int first, int count, cl::Buffer<float>& out, std::size_t out_offset);
  // Grows the map buffers to hold `grids` grids.
  void reserve_maps(std::size_t grids, std::size_t cells);

  cl::DeviceContext* context_;
  ClRasterOptions options_;
  int last_chunks_ = 0;
  int channels_ = 0;
  int num_vertices_ = 0;
  cl::Buffer<float> d_descriptors_;
  cl::Buffer<std::int32_t> d_vertices_;
  cl::Buffer<float> d_weights_;
  ::cl::Kernel kernel_;
};

// Checks that `maps` is consistent for `num_vertices` vertices; throws
// patchseg::Error naming the first bad grid and cell.
void validate_grid_maps(const GridMaps& maps, int num_vertices);

}  // namespace patchseg
