#include "host/descriptors/laplacian_spectrum.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "host/mesh/mesh_geometry.hpp"
#include "tests/host/descriptors/descriptor_test_support.hpp"

using namespace patchseg;
using namespace patchseg::test;

namespace {

// Largest relative residual |L phi - lambda M phi| / (lambda |M phi|) over the pairs with lambda > 0,
// and the largest deviation of Phi^T M Phi from the identity.
void check_eigenpairs(const LaplacianSpectrum& s) {
  const Eigen::Map<const Eigen::VectorXd> m(s.laplacian.mass.data(),
                                            static_cast<Eigen::Index>(s.laplacian.mass.size()));
  const Eigen::MatrixXd gram = s.eigenvectors.transpose() * m.asDiagonal() * s.eigenvectors;
  CHECK((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff() < 1e-8);
  for (int i = 0; i < s.eigenvalues.size(); ++i) {
    const Eigen::VectorXd phi = s.eigenvectors.col(i);
    const Eigen::VectorXd mphi = m.cwiseProduct(phi);
    const double r = (s.laplacian.stiffness * phi - s.eigenvalues[i] * mphi).norm();
    if (s.eigenvalues[i] > 1e-8 * s.eigenvalues.maxCoeff()) {
      CHECK(r / (s.eigenvalues[i] * mphi.norm()) < kEigenResidual);
    }
  }
}

}  // namespace

TEST_CASE("cotangent stiffness is symmetric with zero row sums and the mass sums to the area",
          "[descriptors][laplacian]") {
  const TriangleMesh mesh = make_plane_grid(9, 7, 2.0, 1.5, 0.35, 4);
  for (MassMatrix kind : {MassMatrix::kMixedVoronoi, MassMatrix::kLumpedBarycentric}) {
    LaplaceBeltramiOptions options;
    options.mass = kind;
    const LaplaceBeltrami lb = laplace_beltrami(mesh, options);
    const Eigen::MatrixXd l = Eigen::MatrixXd(lb.stiffness);
    CHECK((l - l.transpose()).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(l.rowwise().sum().cwiseAbs().maxCoeff() < 1e-12);
    double mass = 0.0;
    for (double x : lb.mass) mass += x;
    CHECK(mass == Approx(2.0 * 1.5).epsilon(1e-12));
    // Linear functions are in the kernel of the interior rows (linear precision).
    const Eigen::VectorXd x = mesh.vertices.col(0);
    const Eigen::VectorXd lx = lb.stiffness * x;
    const TriangleMesh& m = mesh;
    for (int v = 0; v < m.num_vertices(); ++v) {
      const Eigen::Vector3d p = m.vertex(v);
      const bool interior = p.x() > 1e-9 && p.x() < 2.0 - 1e-9 && p.y() > 1e-9 && p.y() < 1.5 - 1e-9;
      if (interior) CHECK(std::abs(lx[v]) < 1e-12);
    }
  }
}

TEST_CASE("Lanczos shift-invert agrees with the dense generalized solver", "[descriptors][laplacian]") {
  struct Case {
    const char* name;
    TriangleMesh mesh;
  };
  const Case cases[] = {{"icosphere", make_icosphere(1.3, 2)},
                        {"jittered open plane", make_plane_grid(12, 10, 1.0, 0.8, 0.4, 7)},
                        {"bent ellipsoid", make_bent_ellipsoid(2)}};
  for (const Case& c : cases) {
    for (MassMatrix kind : {MassMatrix::kMixedVoronoi, MassMatrix::kLumpedBarycentric}) {
      INFO(c.name << (kind == MassMatrix::kMixedVoronoi ? " mixed" : " barycentric"));
      SpectrumOptions options;
      options.num_eigenpairs = 30;
      options.operator_options.mass = kind;
      const LaplacianSpectrum lanczos = laplacian_spectrum(c.mesh, options);
      const LaplacianSpectrum dense = dense_laplacian_spectrum(laplace_beltrami(c.mesh, options.operator_options), 30);
      REQUIRE(lanczos.eigenvalues.size() == 30);
      REQUIRE(lanczos.eigenvectors.rows() == c.mesh.num_vertices());
      const double scale = dense.eigenvalues.maxCoeff();
      for (int i = 0; i < 30; ++i) {
        INFO("eigenvalue " << i << ": " << lanczos.eigenvalues[i] << " vs " << dense.eigenvalues[i]);
        CHECK(std::abs(lanczos.eigenvalues[i] - dense.eigenvalues[i]) < kSolverAgreement * scale);
      }
      CHECK(std::abs(lanczos.eigenvalues[0]) < 1e-9 * scale);
      check_eigenpairs(lanczos);
      // The constant mode: phi_0 = 1 / sqrt(area) on a connected mesh.
      const double area = total_area(c.mesh);
      CHECK((lanczos.eigenvectors.col(0).array() - 1.0 / std::sqrt(area)).abs().maxCoeff() < 1e-6);
    }
  }
}

TEST_CASE("the spectrum of a sphere is l(l+1)/R^2 with multiplicity 2l+1", "[descriptors][laplacian]") {
  const double radius = 2.0;
  const TriangleMesh mesh = make_icosphere(radius, 4);  // 2562 vertices
  SpectrumOptions options;
  options.num_eigenpairs = 25;  // l = 0..4
  const LaplacianSpectrum s = laplacian_spectrum(mesh, options);
  int index = 0;
  for (int l = 0; l <= 4; ++l) {
    const double exact = l * (l + 1) / (radius * radius);
    for (int m = 0; m < 2 * l + 1; ++m, ++index) {
      INFO("l " << l << " m " << m << ": " << s.eigenvalues[index] << " vs " << exact);
      if (l == 0) {
        CHECK(std::abs(s.eigenvalues[index]) < 1e-9);
      } else {
        CHECK(std::abs(s.eigenvalues[index] - exact) < kSphereSpectrum * exact);
      }
    }
  }
  check_eigenpairs(s);
}

TEST_CASE("several components give one zero eigenvalue each", "[descriptors][laplacian]") {
  const TriangleMesh a = make_icosphere(1.0, 2);
  const TriangleMesh b = transformed(make_icosphere(0.5, 2), Eigen::Matrix3d::Identity(), Eigen::Vector3d(5, 0, 0));
  const TriangleMesh c =
      transformed(make_plane_grid(6, 6, 1.0, 1.0, 0.2, 3), Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 5, 0));
  const TriangleMesh mesh = merge_meshes(merge_meshes(a, b), c);
  SpectrumOptions options;
  options.num_eigenpairs = 12;
  const LaplacianSpectrum s = laplacian_spectrum(mesh, options);
  REQUIRE(s.eigenvalues.allFinite());
  REQUIRE(s.eigenvectors.allFinite());
  const double top = s.eigenvalues.maxCoeff();
  for (int i = 0; i < 3; ++i) CHECK(std::abs(s.eigenvalues[i]) < 1e-9 * top);
  CHECK(s.eigenvalues[3] > 1e-3 * top);
  check_eigenpairs(s);
  const LaplacianSpectrum dense = dense_laplacian_spectrum(laplace_beltrami(mesh), 12);
  for (int i = 0; i < 12; ++i) CHECK(std::abs(s.eigenvalues[i] - dense.eigenvalues[i]) < kSolverAgreement * top);
}

TEST_CASE("degenerate faces and isolated vertices give finite eigenpairs", "[descriptors][laplacian]") {
  TriangleMesh mesh = make_icosphere(1.0, 2);
  const int nv = mesh.num_vertices();
  // A collinear face hanging on vertex 0 (two new vertices on a line through it),
  // a zero-area face with coincident positions, and one isolated vertex.
  mesh.vertices.conservativeResize(nv + 5, 3);
  const Eigen::Vector3d p0 = mesh.vertex(0);
  mesh.vertices.row(nv) = (p0 + Eigen::Vector3d(0.1, 0, 0)).transpose();
  mesh.vertices.row(nv + 1) = (p0 + Eigen::Vector3d(0.2, 0, 0)).transpose();
  mesh.vertices.row(nv + 2) = (p0 + Eigen::Vector3d(0, 0.3, 0)).transpose();
  mesh.vertices.row(nv + 3) = (p0 + Eigen::Vector3d(0, 0.3, 0)).transpose();
  mesh.vertices.row(nv + 4) = Eigen::RowVector3d(9, 9, 9);
  const int nf = mesh.num_faces();
  mesh.faces.conservativeResize(nf + 2, 3);
  mesh.faces.row(nf) = Eigen::RowVector3i(0, nv, nv + 1);
  mesh.faces.row(nf + 1) = Eigen::RowVector3i(nv + 2, nv + 3, 1);
  const LaplaceBeltrami lb = laplace_beltrami(mesh);
  CHECK(lb.num_degenerate_faces == 2);
  for (int v = nv; v < nv + 5; ++v) CHECK(lb.unsupported[v] == 1);
  CHECK(lb.unsupported[0] == 0);
  CHECK(lb.unsupported[1] == 0);
  SpectrumOptions options;
  options.num_eigenpairs = 20;
  const LaplacianSpectrum s = laplacian_spectrum(mesh, options);
  CHECK(s.eigenvalues.allFinite());
  CHECK(s.eigenvectors.allFinite());
  check_eigenpairs(s);
}
