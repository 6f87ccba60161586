#pragma once
// Mirror images of input grids. A grid's +x axis is the flow direction and
// its y axis has no preferred side, and a mirrored mesh gets the mirrored
// grids (docs/METHOD.md, "Alignment"): a left limb's grid mirrored across
// the x-axis looks like the right limb's, with the same label. The trainer
// mirrors a random share of its samples (TrainerOptions::mirror_probability)
// and predict() can average each grid's probabilities with its mirror's.

#include <cstdint>
#include <vector>

#include "nn/tensor.hpp"

namespace patchseg::nn {

class GridMirror {
 public:
  explicit GridMirror(cl::DeviceContext& context);

  // Mirrors, in place, the samples n of the N x C x R x R `batch` with
  // flags[n] != 0 (flags.size() must be N): row r of every channel swaps
  // with row R - 1 - r (host reference: mirror_raster_rows in
  // host/raster/reference_raster.hpp).
  void mirror(Tensor& batch, const std::vector<std::int32_t>& flags);
  // Mirrors every sample of `batch`.
  void mirror_all(Tensor& batch);

 private:
  cl::DeviceContext* context_;
  cl::Buffer<std::int32_t> flags_;
  ::cl::Kernel kernel_;
};

}  // namespace patchseg::nn
