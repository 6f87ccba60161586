#pragma once
// The Wave Kernel Signature of Aubry, Schlickewei and Cremers ("The wave kernel
// signature: a quantum mechanical approach to shape analysis", 2011):
//   WKS(x, e) = sum_k phi_k(x)^2 exp(-(e - log lambda_k)^2 / (2 sigma^2)) / C_e,
//   C_e = sum_k exp(-(e - log lambda_k)^2 / (2 sigma^2)),
// over the nonzero eigenvalues lambda_k, at log-energies e spread evenly over
// [log lambda_min + m sigma, log lambda_max - m sigma].

#include <Eigen/Core>

#include "host/descriptors/descriptor_block.hpp"
#include "host/descriptors/laplacian_spectrum.hpp"

namespace patchseg {

struct WksOptions {
  // Number of energies (channels), as in the segmentation paper.
  int num_energies = 26;
  // Aubry et al.'s variance rule sigma = w * delta, delta = (e_max - e_min) / N, with
  // w = 7 and the margins e_min = log lambda_min + 2 sigma, e_max = log lambda_max - 2 sigma.
  // The rule is evaluated at the original N = 100 energies, which fixes the band
  // width sigma = 7 R / 128 for a log-eigenvalue range R = log(lambda_max / lambda_min);
  // the num_energies centres are then spread over [e_min, e_max]. Evaluating the
  // rule at N = 26 instead would make sigma = 7 R / 54 and leave the centres
  // only the middle 48 % of the range.
  double variance_factor = 7.0;
  int variance_reference_energies = 100;
  double margin_sigmas = 2.0;
  // Eigenvalues at or below zero_eigenvalue_ratio * lambda_max are the constant
  // modes of the components and are left out (their log is undefined).
  double zero_eigenvalue_ratio = 1e-9;
};

// The energies actually used: log-energy centres and sigma, from the spectrum.
struct WksEnergies {
  Eigen::VectorXd log_energy;  // num_energies centres (log of 1 / squared mesh units)
  double sigma = 0.0;          // Gaussian width in log-energy
};

WksEnergies wks_energies(const Eigen::VectorXd& eigenvalues, const WksOptions& options = {});

// #V by num_energies, row-major; in 1 / squared mesh units (phi^2 scales as
// 1 / area). Throws patchseg::Error with fewer than two nonzero eigenvalues.
DescriptorBlock wave_kernel_signature(const LaplacianSpectrum& spectrum, const WksOptions& options = {});

}  // namespace patchseg
