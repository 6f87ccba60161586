#include "host/descriptors/descriptor_normalization.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"

namespace patchseg {
namespace {

// The valid rows' values, all channels together; throws on a non-finite one.
std::vector<double> valid_values(const DescriptorBlock& block, const VertexData<unsigned char>& valid) {
  if (valid.size() != static_cast<std::size_t>(block.rows()))
    throw Error("descriptor normalization: the validity mask and the descriptor block differ in rows");
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(block.size()));
  for (Eigen::Index v = 0; v < block.rows(); ++v)
    if (valid[v])
      for (Eigen::Index c = 0; c < block.cols(); ++c) {
        if (!std::isfinite(block(v, c)))
          throw DegenerateMeshError("the descriptors of vertex " + std::to_string(v) + " (channel " +
                                    std::to_string(c) + ") are not finite numbers; the mesh is too degenerate there");
        values.push_back(block(v, c));
      }
  return values;
}

// The value of nearest rank floor(q (n - 1)), so the result does not depend on order.
double quantile(std::vector<double>& values, double q) {
  const auto rank = static_cast<std::size_t>(std::floor(q * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank), values.end());
  return values[rank];
}

// Applies `map` to the valid entries and zeroes the rest (and everything when !defined).
template <typename Map>
void map_block(DescriptorBlock& block, const VertexData<unsigned char>& valid, bool defined, Map map) {
  for (Eigen::Index v = 0; v < block.rows(); ++v)
    for (Eigen::Index c = 0; c < block.cols(); ++c) block(v, c) = valid[v] && defined ? map(block(v, c)) : 0.0;
}

}  // namespace

constexpr NamedValue<NormalizationMode> kNormalizationNames[] = {{NormalizationMode::min_max, "minmax"},
                                                                 {NormalizationMode::robust, "robust"}};

const char* normalization_mode_name(NormalizationMode mode) { return name_of(kNormalizationNames, mode); }

NormalizationMode parse_normalization_mode(const std::string& name) {
  return value_named(kNormalizationNames, name, "descriptor normalization");
}

NormalizationRange normalization_range(const DescriptorBlock& block, const VertexData<unsigned char>& valid,
                                       const NormalizationOptions& options) {
  if (!(options.clip_fraction >= 0.0 && options.clip_fraction < 0.5))
    throw Error("the normalization's clip fraction must lie in [0, 0.5)");
  std::vector<double> values = valid_values(block, valid);
  NormalizationRange range;
  if (values.empty()) return range;
  if (options.clip_fraction == 0.0) {
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    range.low = *lo;
    range.high = *hi;
    return range;
  }
  range.low = quantile(values, options.clip_fraction);
  range.high = quantile(values, 1.0 - options.clip_fraction);
  return range;
}

RobustStatistics robust_statistics(const DescriptorBlock& block, const VertexData<unsigned char>& valid) {
  std::vector<double> values = valid_values(block, valid);
  RobustStatistics stats;
  if (values.empty()) return stats;
  stats.median = quantile(values, 0.5);
  stats.interquartile_range = quantile(values, 0.75) - quantile(values, 0.25);
  return stats;
}

void normalize_block(DescriptorBlock& block, const VertexData<unsigned char>& valid,
                     const NormalizationOptions& options) {
  if (options.mode == NormalizationMode::robust) {
    const RobustStatistics stats = robust_statistics(block, valid);
    double scale = stats.interquartile_range;
    if (!(scale > 0.0)) {
      const NormalizationRange full = normalization_range(block, valid, NormalizationOptions{});
      scale = full.high - full.low;
    }
    map_block(block, valid, scale > 0.0, [&](double x) { return 0.5 + 0.5 * std::tanh((x - stats.median) / scale); });
    return;
  }
  const NormalizationRange range = normalization_range(block, valid, options);
  const double span = range.high - range.low;
  map_block(block, valid, span > 0.0,
            [&](double x) { return (std::clamp(x, range.low, range.high) - range.low) / span; });
}

}  // namespace patchseg
