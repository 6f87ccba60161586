#pragma once
// The Laplace equation with Dirichlet conditions, the step the harmonic maps
// of patches and the flow field share: L x = 0 on the free vertices, every
// other vertex held at its given value.

#include <Eigen/Core>
#include <Eigen/Sparse>
#include <vector>

namespace patchseg {

// laplacian     #V by #V (cotangent_laplacian.hpp)
// free_index    #V: v's index among the free vertices, or < 0 for a vertex
//               held at its row of `values`
// num_free      the number of free vertices
// values        #V by k: the held rows on input; the free rows are written
// Returns false (values unchanged) when the reduced system cannot be
// factorized or its solution is not finite.
bool solve_dirichlet(const Eigen::SparseMatrix<double>& laplacian, const std::vector<int>& free_index, int num_free,
                     Eigen::MatrixXd& values);

}  // namespace patchseg
