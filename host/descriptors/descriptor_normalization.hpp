#pragma once
// The paper's normalization: each descriptor kind is mapped to [0, 1] by the
// minimum and maximum over its whole #V by C block on one mesh (not per row or
// per column), optionally after clipping the tails at robust percentiles.

#include "host/descriptors/descriptor_block.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

struct NormalizationOptions {
  // Fraction of the block's values clipped at each end before min-max: values
  // below the clip_fraction quantile or above the (1 - clip_fraction) quantile
  // are set to those quantiles. 0 (default) is the paper's plain min-max.
  double clip_fraction = 0.0;
};

// The range a block is mapped from.
struct NormalizationRange {
  double low = 0.0;
  double high = 0.0;
};

// Range over the rows where `valid` is 1 (all channels of the block together).
NormalizationRange normalization_range(const DescriptorBlock& block,
                                       const VertexData<unsigned char>& valid,
                                       const NormalizationOptions& options = {});

// Maps `block` in place: (clamp(x, low, high) - low) / (high - low) on valid
// rows, 0 on invalid rows; a constant block (high == low) becomes 0.
void normalize_block(DescriptorBlock& block, const VertexData<unsigned char>& valid,
                     const NormalizationOptions& options = {});

}  // namespace patchseg
