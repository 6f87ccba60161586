#pragma once
// The smallest eigenpairs of the Laplace-Beltrami operator, L phi = lambda M phi,
// by Lanczos iterations on the shift-and-invert operator (L - sigma M)^-1 M
// (Spectra::SymGEigsShiftSolver; the shifted matrix is factored once by a
// sparse LDL^T). The kernel (one constant per connected component) is known
// exactly and deflated from the operator; Lanczos finds the rest.

#include <Eigen/Core>

#include "host/geometry/laplace_beltrami.hpp"

namespace patchseg {

struct SpectrumOptions {
  // Number of eigenpairs k (clamped to #V). 100 covers the 26 WKS energies and
  // the SI-HKS times at a fraction of the cost of the 300 of Aubry et al.
  int num_eigenpairs = 100;
  // Shift sigma = shift_area_ratio / (total area). Negative, so L - sigma M is
  // positive definite even with one zero eigenvalue per connected component;
  // in units of 1/area so the iteration is the same at every mesh scale.
  double shift_area_ratio = -1e-2;
  // Lanczos basis size; 0 means max(2k + 1, k + 20), clamped to #V.
  int basis_size = 0;
  // Relative tolerance and iteration cap of the Lanczos solver.
  double tolerance = 1e-10;
  int max_iterations = 1000;
  // After the main run, up to completion_rounds further Lanczos runs of
  // completion_eigenpairs pairs on the operator deflated by everything found
  // look for eigenvalues below lambda_k that a single Krylov sequence missed
  // (it finds only one vector of an exactly repeated eigenvalue, which symmetric
  // meshes have); each round that finds some merges them and tries again.
  int completion_rounds = 8;
  int completion_eigenpairs = 6;
  // At or below this many vertices, or when k >= #V - 1, the dense generalized
  // solver (Eigen::GeneralizedSelfAdjointEigenSolver) is used instead.
  int dense_max_vertices = 0;
  LaplaceBeltramiOptions operator_options;
};

struct LaplacianSpectrum {
  // k eigenvalues in increasing order, in 1 / squared mesh units (>= 0; the
  // zero eigenvalues of the components come out as round-off around 0).
  Eigen::VectorXd eigenvalues;
  // #V by k eigenvectors, M-orthonormal: phi_i^T M phi_j = delta_ij.
  Eigen::MatrixXd eigenvectors;
  // The operator they belong to.
  LaplaceBeltrami laplacian;
  int iterations = 0;  // Lanczos restarts summed over the main and completion runs (0 if dense)
};

// Throws patchseg::Error when the Lanczos iteration does not converge.
LaplacianSpectrum laplacian_spectrum(const TriangleMesh& mesh, const SpectrumOptions& options = {});

// Eigenpairs of an already assembled operator.
LaplacianSpectrum laplacian_spectrum(LaplaceBeltrami laplacian, const SpectrumOptions& options = {});

// Dense reference: all #V eigenpairs (the first k returned), for tests and small meshes.
LaplacianSpectrum dense_laplacian_spectrum(LaplaceBeltrami laplacian, int num_eigenpairs);

}  // namespace patchseg
