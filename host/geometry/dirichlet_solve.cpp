#include "host/geometry/dirichlet_solve.hpp"

#include <Eigen/SparseCholesky>

namespace patchseg {

bool solve_dirichlet(const Eigen::SparseMatrix<double>& laplacian, const std::vector<int>& free_index, int num_free,
                     Eigen::MatrixXd& values) {
  if (num_free == 0) return true;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(laplacian.nonZeros()));
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(num_free, values.cols());
  for (Eigen::Index col = 0; col < laplacian.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(laplacian, col); it; ++it) {
      const int row = free_index[static_cast<std::size_t>(it.row())];
      if (row < 0) continue;
      const int free_col = free_index[static_cast<std::size_t>(col)];
      if (free_col >= 0)
        triplets.emplace_back(row, free_col, it.value());
      else
        rhs.row(row) -= it.value() * values.row(col);
    }
  Eigen::SparseMatrix<double> system(num_free, num_free);
  system.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::MatrixXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite()) return false;
  for (std::size_t v = 0; v < free_index.size(); ++v)
    if (free_index[v] >= 0) values.row(static_cast<Eigen::Index>(v)) = x.row(free_index[v]);
  return true;
}

}  // namespace patchseg
