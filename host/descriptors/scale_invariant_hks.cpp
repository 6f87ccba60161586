#include "host/descriptors/scale_invariant_hks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>

#include "host/core/error.hpp"

namespace patchseg {

DescriptorBlock scale_invariant_hks(const LaplacianSpectrum& spectrum, const SiHksOptions& options) {
  if (!(options.tau_step > 0.0) || !(options.tau_max > options.tau_min) || !(options.alpha > 1.0))
    throw Error("the scale-invariant heat kernel signature needs alpha > 1, tau_step > 0 and tau_max > tau_min");
  const int num_times = static_cast<int>(std::floor((options.tau_max - options.tau_min) / options.tau_step + 1e-9)) + 1;
  const int num_diffs = num_times - 1;
  if (options.num_frequencies < 1 || options.num_frequencies > num_diffs / 2 + 1)
    throw Error("the scale-invariant heat kernel signature takes 1 to " + std::to_string(num_diffs / 2 + 1) +
                " frequencies, not " + std::to_string(options.num_frequencies));
  const auto& mass = spectrum.laplacian.mass;
  const double area = std::accumulate(mass.begin(), mass.end(), 0.0);
  const int nk = static_cast<int>(spectrum.eigenvalues.size());
  const int nv = static_cast<int>(spectrum.eigenvectors.rows());

  // Decay factors exp(-lambda_k t_j); round-off negative eigenvalues count as 0.
  Eigen::MatrixXd decay(nk, num_times);
  for (int j = 0; j < num_times; ++j) {
    const double t = area * std::pow(options.alpha, options.tau_min + j * options.tau_step);
    for (int k = 0; k < nk; ++k) decay(k, j) = std::exp(-std::max(spectrum.eigenvalues[k], 0.0) * t);
  }
  const Eigen::MatrixXd squared = spectrum.eigenvectors.array().square().matrix();
  const Eigen::MatrixXd hks = squared * decay;  // #V by num_times

  // DFT table of the first frequencies over the num_diffs differences.
  const int nf = options.num_frequencies;
  Eigen::MatrixXd cos_table(num_diffs, nf), sin_table(num_diffs, nf);
  for (int n = 0; n < num_diffs; ++n)
    for (int f = 0; f < nf; ++f) {
      const double phase = 2.0 * std::numbers::pi * f * n / num_diffs;
      cos_table(n, f) = std::cos(phase);
      sin_table(n, f) = std::sin(phase);
    }
  // Smallest heat value kept before the log (guards vertices whose truncated
  // sum underflows; h >= phi_0^2 > 0 on a supported vertex).
  const double floor = std::numeric_limits<double>::min();
  Eigen::MatrixXd diffs(nv, num_diffs);
  for (int v = 0; v < nv; ++v) {
    double previous = std::log(std::max(hks(v, 0), floor));
    for (int n = 0; n < num_diffs; ++n) {
      const double current = std::log(std::max(hks(v, n + 1), floor));
      diffs(v, n) = current - previous;
      previous = current;
    }
  }
  const Eigen::MatrixXd re = diffs * cos_table, im = diffs * sin_table;
  DescriptorBlock out(nv, nf);
  out = (re.array().square() + im.array().square()).sqrt().matrix();
  return out;
}

}  // namespace patchseg
