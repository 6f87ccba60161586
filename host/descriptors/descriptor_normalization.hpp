#pragma once
// Each descriptor kind is mapped to [0, 1] over its whole #V by C block on one
// mesh (not per row or per column): by the paper's minimum and maximum,
// optionally after clipping the tails at percentiles, or robustly by the
// block's median and interquartile range.

#include <string>

#include "host/descriptors/descriptor_block.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

enum class NormalizationMode {
  // (clamp(x, low, high) - low) / (high - low): the paper's min-max, with
  // [low, high] the clipped range (normalization_range).
  min_max,
  // 0.5 + 0.5 tanh((x - median) / IQR): the median maps to 0.5 whatever the
  // tails do, so a few extreme values (curvature spikes at bad triangles)
  // cannot shift the bulk of the channel the way they shift min-max.
  robust,
};

// "minmax" / "robust", and back; parse throws patchseg::Error on other names.
const char* normalization_mode_name(NormalizationMode mode);
NormalizationMode parse_normalization_mode(const std::string& name);

struct NormalizationOptions {
  NormalizationMode mode = NormalizationMode::min_max;
  // Fraction of the block's values clipped at each end before min-max: values
  // below the clip_fraction quantile or above the (1 - clip_fraction) quantile
  // are set to those quantiles. 0 (default) is the paper's plain min-max.
  // Min-max mode only.
  double clip_fraction = 0.0;
};

// The range a block is mapped from.
struct NormalizationRange {
  double low = 0.0;
  double high = 0.0;
};

// Range over the rows where `valid` is 1 (all channels of the block together).
NormalizationRange normalization_range(const DescriptorBlock& block, const VertexData<unsigned char>& valid,
                                       const NormalizationOptions& options = {});

// Median and interquartile range over the valid rows (nearest-rank quantiles).
struct RobustStatistics {
  double median = 0.0;
  double interquartile_range = 0.0;
};
RobustStatistics robust_statistics(const DescriptorBlock& block, const VertexData<unsigned char>& valid);

// Maps `block` in place by options.mode on valid rows, 0 on invalid rows; a
// constant block becomes 0. Robust mode divides by the full range where
// the IQR is 0 (more than half the values equal).
void normalize_block(DescriptorBlock& block, const VertexData<unsigned char>& valid,
                     const NormalizationOptions& options = {});

}  // namespace patchseg
