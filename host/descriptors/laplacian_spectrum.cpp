#include "host/descriptors/laplacian_spectrum.hpp"

#include <Spectra/SymGEigsShiftSolver.h>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <numeric>
#include <string>

#include "host/core/error.hpp"
#include "host/core/message_text.hpp"

namespace patchseg {
namespace {

// y = (L - sigma M)^-1 x with one sparse LDL^T factorization per shift
// (Spectra's own SymShiftInvert uses a SparseLU, which ignores the symmetry).
class LdltShiftInvert {
 public:
  using Scalar = double;
  LdltShiftInvert(const Eigen::SparseMatrix<double>& stiffness, const VertexData<double>& mass)
      : stiffness_(stiffness), mass_(mass) {}
  Eigen::Index rows() const { return stiffness_.rows(); }
  Eigen::Index cols() const { return stiffness_.cols(); }
  void set_shift(double sigma) {
    if (factored_ && sigma == sigma_) return;  // Spectra sets the shift once per solver
    factored_ = true;
    sigma_ = sigma;
    Eigen::SparseMatrix<double> shifted = stiffness_;
    for (int v = 0; v < shifted.rows(); ++v) shifted.coeffRef(v, v) -= sigma * mass_[v];
    solver_.compute(shifted);
    if (solver_.info() != Eigen::Success)
      throw DegenerateMeshError("the Laplace-Beltrami operator of the mesh could not be factorized (shift " +
                                std::to_string(sigma) + "); its geometry is too degenerate for a spectrum");
  }
  // Spectra applies (L - sigma M)^-1 to M x; with a deflation basis Z
  // (M-orthonormal eigenvectors already known) the input is first made
  // M-orthogonal to Z (x := x - M Z Z^T x, as the input here is M times the
  // Lanczos vector), so the known eigenpairs drop out of the operator's range and
  // Lanczos converges to the next ones.
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    if (deflation_ == nullptr || deflation_->cols() == 0) {
      y.noalias() = solver_.solve(x);
      return;
    }
    const Eigen::VectorXd coefficients = deflation_->transpose() * x;
    Eigen::VectorXd projected = x - mass_vector().cwiseProduct(*deflation_ * coefficients);
    y.noalias() = solver_.solve(projected);
    const Eigen::VectorXd back = deflation_->transpose() * mass_vector().cwiseProduct(y);
    y.noalias() -= *deflation_ * back;
  }
  void set_deflation(const Eigen::MatrixXd* basis) { deflation_ = basis; }

 private:
  Eigen::Map<const Eigen::VectorXd> mass_vector() const {
    return Eigen::Map<const Eigen::VectorXd>(mass_.data(), rows());
  }
  const Eigen::SparseMatrix<double>& stiffness_;
  const VertexData<double>& mass_;
  const Eigen::MatrixXd* deflation_ = nullptr;
  bool factored_ = false;
  double sigma_ = 0.0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
};

// y = M x for the diagonal mass matrix.
class DiagonalMassProduct {
 public:
  using Scalar = double;
  explicit DiagonalMassProduct(const VertexData<double>& mass) : mass_(mass) {}
  Eigen::Index rows() const { return static_cast<Eigen::Index>(mass_.size()); }
  Eigen::Index cols() const { return rows(); }
  void perform_op(const double* x_in, double* y_out) const {
    for (std::size_t i = 0; i < mass_.size(); ++i) y_out[i] = mass_[i] * x_in[i];
  }

 private:
  const VertexData<double>& mass_;
};

double total_mass(const VertexData<double>& mass) { return std::accumulate(mass.begin(), mass.end(), 0.0); }

// Sorts eigenpairs by increasing eigenvalue and M-normalizes the vectors.
void sort_and_normalize(LaplacianSpectrum& s) {
  const int k = static_cast<int>(s.eigenvalues.size());
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s.eigenvalues[a] < s.eigenvalues[b]; });
  Eigen::VectorXd values(k);
  Eigen::MatrixXd vectors(s.eigenvectors.rows(), k);
  const Eigen::Map<const Eigen::VectorXd> mass(s.laplacian.mass.data(),
                                               static_cast<Eigen::Index>(s.laplacian.mass.size()));
  for (int i = 0; i < k; ++i) {
    values[i] = s.eigenvalues[order[i]];
    Eigen::VectorXd phi = s.eigenvectors.col(order[i]);
    const double norm = std::sqrt(phi.dot(mass.cwiseProduct(phi)));
    if (norm > 0.0) phi /= norm;
    // Fix the sign so the result does not depend on the iteration's start:
    // the entry of largest magnitude is positive.
    Eigen::Index arg = 0;
    phi.cwiseAbs().maxCoeff(&arg);
    if (phi[arg] < 0.0) phi = -phi;
    vectors.col(i) = phi;
  }
  s.eigenvalues = std::move(values);
  s.eigenvectors = std::move(vectors);
}

// M-orthonormal basis of the kernel of L: the indicator of each connected
// component of the stiffness pattern (faces that are not degenerate), scaled by
// 1 / sqrt(component mass). A vertex without stiffness is its own component.
Eigen::MatrixXd null_space_basis(const LaplaceBeltrami& lb) {
  const int n = static_cast<int>(lb.stiffness.rows());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (int col = 0; col < lb.stiffness.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(lb.stiffness, col); it; ++it) {
      const int a = find(static_cast<int>(it.row())), b = find(col);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> component(n, -1);
  int count = 0;
  for (int v = 0; v < n; ++v) {
    const int root = find(v);
    if (component[root] < 0) component[root] = count++;
    component[v] = component[root];
  }
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(n, count);
  std::vector<double> mass(count, 0.0);
  for (int v = 0; v < n; ++v) mass[component[v]] += lb.mass[v];
  for (int v = 0; v < n; ++v) basis(v, component[v]) = 1.0 / std::sqrt(mass[component[v]]);
  return basis;
}

}  // namespace

LaplacianSpectrum dense_laplacian_spectrum(LaplaceBeltrami laplacian, int num_eigenpairs) {
  const int n = static_cast<int>(laplacian.stiffness.rows());
  const int k = std::clamp(num_eigenpairs, 0, n);
  const Eigen::MatrixXd a = Eigen::MatrixXd(laplacian.stiffness);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, n);
  for (int v = 0; v < n; ++v) b(v, v) = laplacian.mass[v];
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(a, b);
  if (solver.info() != Eigen::Success)
    throw DegenerateMeshError("the eigenvalues of the mesh's Laplace-Beltrami operator could not be computed");
  LaplacianSpectrum s;
  s.eigenvalues = solver.eigenvalues().head(k);
  s.eigenvectors = solver.eigenvectors().leftCols(k);
  s.laplacian = std::move(laplacian);
  sort_and_normalize(s);
  return s;
}

LaplacianSpectrum laplacian_spectrum(LaplaceBeltrami laplacian, const SpectrumOptions& options) {
  const int n = static_cast<int>(laplacian.stiffness.rows());
  if (n == 0) throw Error("a Laplace-Beltrami spectrum of a mesh without vertices");
  if (options.num_eigenpairs < 1)
    throw Error("the number of eigenpairs must be positive, not " + std::to_string(options.num_eigenpairs));
  const int k = std::min(options.num_eigenpairs, n);
  if (n <= options.dense_max_vertices || k >= n - 1) return dense_laplacian_spectrum(std::move(laplacian), k);

  // The kernel is known exactly: one M-normalized indicator per component.
  Eigen::MatrixXd found = null_space_basis(laplacian);
  std::vector<double> found_values(static_cast<std::size_t>(found.cols()), 0.0);
  const double sigma = options.shift_area_ratio / total_mass(laplacian.mass);
  LdltShiftInvert op(laplacian.stiffness, laplacian.mass);
  op.set_shift(sigma);
  DiagonalMassProduct bop(laplacian.mass);
  int restarts = 0;

  // Lanczos for the `wanted` smallest eigenpairs M-orthogonal to `found`.
  const auto run = [&](int wanted, Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
    const int room = n - static_cast<int>(found.cols());
    wanted = std::min(wanted, room - 1);
    if (wanted < 1) {
      values.resize(0);
      vectors.resize(n, 0);
      return;
    }
    int ncv = options.basis_size > 0 ? options.basis_size : std::max(2 * wanted + 1, wanted + 20);
    ncv = std::clamp(ncv, wanted + 1, room);
    op.set_deflation(&found);
    Spectra::SymGEigsShiftSolver<LdltShiftInvert, DiagonalMassProduct, Spectra::GEigsMode::ShiftInvert> solver(
        op, bop, wanted, ncv, sigma);
    solver.init();
    const Eigen::Index converged = solver.compute(Spectra::SortRule::LargestMagn, options.max_iterations,
                                                  options.tolerance, Spectra::SortRule::SmallestAlge);
    restarts += static_cast<int>(solver.num_iterations());
    if (solver.info() != Spectra::CompInfo::Successful || converged < wanted)
      throw DegenerateMeshError("the Laplace-Beltrami spectrum of the mesh (" + count_of(n, "vertex", "vertices") +
                                ") did not converge: " + std::to_string(converged) + " of " + std::to_string(wanted) +
                                " eigenpairs after " + std::to_string(solver.num_iterations()) +
                                " restarts of a Lanczos basis of " + std::to_string(ncv) + " vectors");
    values = solver.eigenvalues();
    vectors = solver.eigenvectors();
  };
  // Appends pairs after making them M-orthonormal to `found` (twice classical
  // Gram-Schmidt in the M inner product), with the Rayleigh quotient as value.
  const Eigen::Map<const Eigen::VectorXd> mass(laplacian.mass.data(), n);
  const auto append = [&](const Eigen::VectorXd& values, const Eigen::MatrixXd& vectors) {
    for (Eigen::Index i = 0; i < vectors.cols(); ++i) {
      Eigen::VectorXd phi = vectors.col(i);
      for (int pass = 0; pass < 2; ++pass) {
        const Eigen::VectorXd c = found.transpose() * mass.cwiseProduct(phi);
        phi -= found * c;
        const double norm = std::sqrt(phi.dot(mass.cwiseProduct(phi)));
        if (!(norm > 0.0)) break;
        phi /= norm;
      }
      const double norm = std::sqrt(phi.dot(mass.cwiseProduct(phi)));
      if (!(std::abs(norm - 1.0) < 1e-6)) continue;  // already in the span of `found`
      found.conservativeResize(n, found.cols() + 1);
      found.col(found.cols() - 1) = phi;
      found_values.push_back(phi.dot(laplacian.stiffness * phi));
      (void)values;
    }
  };
  // Keeps the k smallest found pairs; returns the largest kept eigenvalue.
  const auto truncate = [&]() {
    std::vector<int> order(found_values.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return found_values[a] < found_values[b]; });
    order.resize(std::min<std::size_t>(order.size(), static_cast<std::size_t>(k)));
    Eigen::MatrixXd vectors(n, static_cast<Eigen::Index>(order.size()));
    std::vector<double> values;
    for (std::size_t i = 0; i < order.size(); ++i) {
      vectors.col(static_cast<Eigen::Index>(i)) = found.col(order[i]);
      values.push_back(found_values[order[i]]);
    }
    found = std::move(vectors);
    found_values = std::move(values);
    return found_values.empty() ? 0.0 : found_values.back();
  };

  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  if (found.cols() < k) {
    run(k - static_cast<int>(found.cols()), values, vectors);
    append(values, vectors);
  }
  double top = truncate();
  // A single Krylov sequence finds one vector per exactly repeated eigenvalue
  // (symmetric meshes); look for missed pairs below lambda_k in the complement.
  for (int round = 0; round < options.completion_rounds; ++round) {
    run(options.completion_eigenpairs, values, vectors);
    const double below = top - options.tolerance * std::max(std::abs(top), 1.0 / total_mass(laplacian.mass));
    if (values.size() == 0 || values.minCoeff() >= below) break;
    append(values, vectors);
    top = truncate();
  }

  LaplacianSpectrum s;
  s.eigenvalues =
      Eigen::Map<const Eigen::VectorXd>(found_values.data(), static_cast<Eigen::Index>(found_values.size()));
  s.eigenvectors = std::move(found);
  s.iterations = restarts;
  s.laplacian = std::move(laplacian);
  sort_and_normalize(s);
  return s;
}

LaplacianSpectrum laplacian_spectrum(const TriangleMesh& mesh, const SpectrumOptions& options) {
  return laplacian_spectrum(laplace_beltrami(mesh, options.operator_options), options);
}

}  // namespace patchseg
