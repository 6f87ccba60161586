#include "host/geometry/cotangent_laplacian.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "host/geometry/laplace_beltrami.hpp"
#include "host/mesh/mesh_primitives.hpp"

using namespace patchseg;

TEST_CASE("half cotangents of an equilateral and a right triangle", "[geometry]") {
  const Eigen::Vector3d equilateral(2.0, 2.0, 2.0);
  for (int k = 0; k < 3; ++k) CHECK(half_cotangent(equilateral, k) == Approx(0.5 / std::sqrt(3.0)).epsilon(1e-14));
  // Corner 0 between edges 0 (length 3) and 2 (length 4) is the right angle.
  const Eigen::Vector3d right(3.0, 5.0, 4.0);
  CHECK(half_cotangent(right, 0) == Approx(0.0).margin(1e-15));
  CHECK(half_cotangent(right, 1) == Approx(0.5 * 3.0 / 5.0 * 5.0 / 4.0).epsilon(1e-14));
  CHECK(half_cotangent(Eigen::Vector3d(1.0, 2.0, 1.0), 0) == 0.0);  // collinear
}

TEST_CASE("the Laplacian from edge lengths is the mesh operator's stiffness", "[geometry]") {
  // Both weightings (corner geometry of the embedded mesh, Heron's formula on
  // its lengths) go through the same assembly; on a mesh without degenerate
  // faces they agree to rounding.
  const TriangleMesh mesh = make_plane_grid(7, 5, 2.0, 1.0, 0.2, 11);
  const Eigen::SparseMatrix<double> from_lengths =
      cotangent_laplacian(mesh.num_vertices(), mesh.faces, face_edge_lengths(mesh));
  const Eigen::SparseMatrix<double> stiffness = laplace_beltrami(mesh).stiffness;
  CHECK(from_lengths.nonZeros() == stiffness.nonZeros());
  CHECK((Eigen::MatrixXd(from_lengths) - Eigen::MatrixXd(stiffness)).cwiseAbs().maxCoeff() < 1e-12);
  // Rows sum to zero (constants are harmonic).
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(mesh.num_vertices());
  CHECK((stiffness * ones).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("skipped faces add no entries to the Laplacian", "[geometry]") {
  Triangles faces(2, 3);
  faces << 0, 1, 2, 2, 1, 3;
  FaceData<Eigen::Vector3d> weights(2, Eigen::Vector3d(0.5, 0.5, 0.5));
  FaceData<unsigned char> skip(2, 0);
  skip[1] = 1;
  const Eigen::SparseMatrix<double> l = cotangent_laplacian(4, faces, weights, skip);
  CHECK(l.coeff(3, 3) == 0.0);
  CHECK(l.col(3).nonZeros() == 0);
  CHECK(l.coeff(1, 2) == -0.5);
  CHECK(cotangent_laplacian(4, faces, weights).coeff(1, 2) == -1.0);
}
