#include "host/descriptors/wave_kernel_signature.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "host/core/error.hpp"
#include "host/core/message_text.hpp"

namespace patchseg {
namespace {

std::vector<int> nonzero_modes(const Eigen::VectorXd& eigenvalues, double ratio) {
  const double top = eigenvalues.size() ? eigenvalues.maxCoeff() : 0.0;
  std::vector<int> modes;
  for (int i = 0; i < eigenvalues.size(); ++i)
    if (eigenvalues[i] > ratio * top && eigenvalues[i] > 0.0) modes.push_back(i);
  return modes;
}

}  // namespace

WksEnergies wks_energies(const Eigen::VectorXd& eigenvalues, const WksOptions& options) {
  if (options.num_energies < 1 || options.variance_reference_energies < 1)
    throw Error("the wave kernel signature needs a positive number of energies");
  const std::vector<int> modes = nonzero_modes(eigenvalues, options.zero_eigenvalue_ratio);
  if (modes.size() < 2)
    throw DegenerateMeshError(
        "the mesh's Laplace-Beltrami spectrum has " +
        count_of(modes.size(), "nonzero eigenvalue", "nonzero eigenvalues") + " among its first " +
        std::to_string(eigenvalues.size()) +
        "; the wave kernel signature needs at least two (a mesh of very few vertices, or of as many separate pieces as "
        "eigenpairs computed)");
  double lo = INFINITY, hi = -INFINITY;
  for (int i : modes) {
    lo = std::min(lo, std::log(eigenvalues[i]));
    hi = std::max(hi, std::log(eigenvalues[i]));
  }
  const double range = hi - lo;
  // sigma = w (R - 2 m sigma) / N  =>  sigma = w R / (N + 2 m w).
  const double w = options.variance_factor, m = options.margin_sigmas;
  const double n_ref = options.variance_reference_energies;
  WksEnergies e;
  e.sigma = w * range / (n_ref + 2.0 * m * w);
  const double first = lo + m * e.sigma, last = hi - m * e.sigma;
  e.log_energy.resize(options.num_energies);
  for (int i = 0; i < options.num_energies; ++i)
    e.log_energy[i] =
        options.num_energies == 1 ? 0.5 * (first + last) : first + (last - first) * i / (options.num_energies - 1);
  if (!(e.sigma > 0.0))
    throw DegenerateMeshError(
        "all nonzero eigenvalues of the mesh's Laplace-Beltrami spectrum are equal, so the wave kernel signature has "
        "no "
        "energy range to sample");
  return e;
}

DescriptorBlock wave_kernel_signature(const LaplacianSpectrum& spectrum, const WksOptions& options) {
  const WksEnergies energies = wks_energies(spectrum.eigenvalues, options);
  const std::vector<int> modes = nonzero_modes(spectrum.eigenvalues, options.zero_eigenvalue_ratio);
  const int nk = static_cast<int>(modes.size()), ne = options.num_energies;
  // Filter weights G(k, e), each energy's column divided by its sum C_e.
  Eigen::MatrixXd filter(nk, ne);
  for (int j = 0; j < ne; ++j) {
    double sum = 0.0;
    for (int a = 0; a < nk; ++a) {
      const double d = energies.log_energy[j] - std::log(spectrum.eigenvalues[modes[a]]);
      filter(a, j) = std::exp(-d * d / (2.0 * energies.sigma * energies.sigma));
      sum += filter(a, j);
    }
    filter.col(j) /= sum;
  }
  const int nv = static_cast<int>(spectrum.eigenvectors.rows());
  Eigen::MatrixXd squared(nv, nk);
  for (int a = 0; a < nk; ++a) squared.col(a) = spectrum.eigenvectors.col(modes[a]).array().square();
  DescriptorBlock wks = squared * filter;
  return wks;
}

}  // namespace patchseg
