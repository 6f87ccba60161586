#pragma once
// The scale-invariant heat kernel signature of Bronstein and Kokkinos
// ("Scale-invariant heat kernel signatures for non-rigid shape recognition", 2010):
// the heat kernel signature h(x, t) = sum_k exp(-lambda_k t) phi_k(x)^2 sampled at
// logarithmically spaced times t = A alpha^tau, then log, a forward difference in
// tau, and the magnitudes of the first frequencies of its discrete Fourier transform.

#include "host/descriptors/descriptor_block.hpp"
#include "host/descriptors/laplacian_spectrum.hpp"

namespace patchseg {

struct SiHksOptions {
  // Time base alpha and the exponent range tau = tau_min, tau_min + tau_step, ..., tau_max.
  // Bronstein and Kokkinos use alpha = 2 and steps of 1/16. Times are in units of
  // the total area A (t = A alpha^tau), so lambda t does not change when the mesh
  // is scaled; [-16, 2] spans t from A / 65536 (well below 1 / lambda_100 on a body
  // shape) to 4 A (where only the constant modes are left), so log h is flat at
  // both ends of the window.
  double alpha = 2.0;
  double tau_min = -16.0;
  double tau_max = 2.0;
  double tau_step = 1.0 / 16.0;
  // Number of DFT magnitudes kept, from frequency 0 up: 19, the count the
  // segmentation paper's 50-feature set implies (50 = 19 + 26 + 4 + 1).
  int num_frequencies = 19;
};

// #V by num_frequencies, row-major, dimensionless.
DescriptorBlock scale_invariant_hks(const LaplacianSpectrum& spectrum, const SiHksOptions& options = {});

}  // namespace patchseg
