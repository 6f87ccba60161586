#pragma once
// The statistic every benchmark reports: the median of its timed repetitions.

#include <algorithm>
#include <vector>

namespace patchseg::bench {

// Median of `values` (the mean of the two middle values for an even count).
inline double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace patchseg::bench
