#include "host/descriptors/descriptor_normalization.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "host/core/error.hpp"

namespace patchseg {

NormalizationRange normalization_range(const DescriptorBlock& block,
                                       const VertexData<unsigned char>& valid,
                                       const NormalizationOptions& options) {
  if (!(options.clip_fraction >= 0.0 && options.clip_fraction < 0.5))
    throw Error("normalization: clip_fraction must be in [0, 0.5)");
  if (valid.size() != static_cast<std::size_t>(block.rows()))
    throw Error("normalization: validity mask size does not match the block's rows");
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(block.size()));
  for (Eigen::Index v = 0; v < block.rows(); ++v)
    if (valid[v])
      for (Eigen::Index c = 0; c < block.cols(); ++c) {
        if (!std::isfinite(block(v, c)))
          throw Error("normalization: non-finite descriptor value at vertex " + std::to_string(v) +
                      ", channel " + std::to_string(c));
        values.push_back(block(v, c));
      }
  NormalizationRange range;
  if (values.empty()) return range;
  if (options.clip_fraction == 0.0) {
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    range.low = *lo;
    range.high = *hi;
    return range;
  }
  // Quantiles by rank (nearest rank, floor), so the result does not depend on order.
  const std::size_t n = values.size();
  const auto rank = static_cast<std::size_t>(std::floor(options.clip_fraction * (n - 1)));
  std::nth_element(values.begin(), values.begin() + rank, values.end());
  range.low = values[rank];
  std::nth_element(values.begin(), values.begin() + (n - 1 - rank), values.end());
  range.high = values[n - 1 - rank];
  return range;
}

void normalize_block(DescriptorBlock& block, const VertexData<unsigned char>& valid,
                     const NormalizationOptions& options) {
  const NormalizationRange range = normalization_range(block, valid, options);
  const double span = range.high - range.low;
  for (Eigen::Index v = 0; v < block.rows(); ++v)
    for (Eigen::Index c = 0; c < block.cols(); ++c) {
      if (!valid[v] || !(span > 0.0)) {
        block(v, c) = 0.0;
        continue;
      }
      block(v, c) = (std::clamp(block(v, c), range.low, range.high) - range.low) / span;
    }
}

}  // namespace patchseg
