#include "host/geometry/dirichlet_solve.hpp"

#include <catch2/catch.hpp>

#include "host/geometry/cotangent_laplacian.hpp"
#include "host/mesh/mesh_primitives.hpp"

using namespace patchseg;

namespace {

bool on_border(const TriangleMesh& mesh, int v) {
  const double x = mesh.vertices(v, 0), y = mesh.vertices(v, 1);
  return x < 1e-12 || y < 1e-12 || x > 1 - 1e-12 || y > 1 - 1e-12;
}

}  // namespace

TEST_CASE("the Dirichlet solve reproduces linear functions on a jittered planar grid", "[geometry][dirichlet]") {
  // The cotangent Laplacian of a planar triangulation is exact on linear
  // functions, so held border values of two linear functions give them inside.
  const TriangleMesh mesh = make_plane_grid(7, 6, 1.0, 1.0, 0.2);
  const int n = mesh.num_vertices();
  std::vector<int> free_index(n, -1);
  int num_free = 0;
  Eigen::MatrixXd values = Eigen::MatrixXd::Constant(n, 2, 99.0);
  for (int v = 0; v < n; ++v) {
    if (on_border(mesh, v)) {
      values(v, 0) = 2 * mesh.vertices(v, 0) + 3 * mesh.vertices(v, 1);
      values(v, 1) = 1 - mesh.vertices(v, 0);
    } else {
      free_index[v] = num_free++;
    }
  }
  REQUIRE(num_free > 10);
  REQUIRE(solve_dirichlet(cotangent_laplacian(n, mesh.faces, face_edge_lengths(mesh)), free_index, num_free, values));
  for (int v = 0; v < n; ++v) {
    INFO("vertex " << v);
    CHECK(values(v, 0) == Approx(2 * mesh.vertices(v, 0) + 3 * mesh.vertices(v, 1)).margin(1e-12));
    CHECK(values(v, 1) == Approx(1 - mesh.vertices(v, 0)).margin(1e-12));
  }
}

TEST_CASE("the Dirichlet solve refuses a free vertex without edges and leaves the values", "[geometry][dirichlet]") {
  const TriangleMesh mesh = make_plane_grid(3, 3, 1.0, 1.0);
  const int n = mesh.num_vertices();
  // One vertex more than the mesh has: free, in no face, so its row is empty.
  const Eigen::SparseMatrix<double> laplacian = cotangent_laplacian(n + 1, mesh.faces, face_edge_lengths(mesh));
  std::vector<int> free_index(n + 1, -1);
  free_index[n] = 0;
  Eigen::MatrixXd values = Eigen::MatrixXd::Ones(n + 1, 1);
  CHECK_FALSE(solve_dirichlet(laplacian, free_index, 1, values));
  CHECK(values == Eigen::MatrixXd::Ones(n + 1, 1));
  // No free vertex: nothing to solve.
  std::vector<int> none(n + 1, -1);
  CHECK(solve_dirichlet(laplacian, none, 0, values));
}
