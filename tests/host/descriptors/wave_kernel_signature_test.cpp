#include "host/descriptors/wave_kernel_signature.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "host/core/error.hpp"
#include "tests/host/descriptors/descriptor_test_support.hpp"

using namespace patchseg;
using namespace patchseg::test;

TEST_CASE("WKS energies follow the variance rule with 2 sigma margins", "[descriptors][wks]") {
  Eigen::VectorXd eigenvalues(5);
  eigenvalues << 1e-14, 2.0, 3.0, 50.0, 200.0;
  const WksEnergies e = wks_energies(eigenvalues);
  const double range = std::log(200.0) - std::log(2.0);
  CHECK(e.sigma == Approx(7.0 * range / 128.0));
  REQUIRE(e.log_energy.size() == 26);
  CHECK(e.log_energy[0] == Approx(std::log(2.0) + 2.0 * e.sigma));
  CHECK(e.log_energy[25] == Approx(std::log(200.0) - 2.0 * e.sigma));
  for (int i = 1; i < 26; ++i) CHECK(e.log_energy[i] - e.log_energy[i - 1] == Approx((range - 4.0 * e.sigma) / 25.0));
  // The rule itself: sigma = 7 delta with delta = (e_max - e_min) / 100.
  CHECK(e.sigma == Approx(7.0 * (range - 4.0 * e.sigma) / 100.0));
}

TEST_CASE("WKS integrates to one over the surface at every energy", "[descriptors][wks]") {
  // sum_x m_x WKS(x, e) = sum_k g_e(lambda_k) (phi_k^T M phi_k) / C_e = 1.
  const TriangleMesh mesh = make_bent_ellipsoid(3);
  SpectrumOptions options;
  options.num_eigenpairs = 60;
  const LaplacianSpectrum s = laplacian_spectrum(mesh, options);
  const DescriptorBlock wks = wave_kernel_signature(s);
  REQUIRE(wks.rows() == mesh.num_vertices());
  REQUIRE(wks.cols() == 26);
  CHECK((wks.array() > 0.0).all());
  for (int e = 0; e < 26; ++e) {
    double integral = 0.0;
    for (int v = 0; v < mesh.num_vertices(); ++v) integral += s.laplacian.mass[v] * wks(v, e);
    CHECK(integral == Approx(1.0).epsilon(1e-9));
  }
}

TEST_CASE("WKS is nearly constant on a sphere and scales as 1 / area", "[descriptors][wks]") {
  // On a sphere sum_m Y_lm^2 = (2l + 1) / (4 pi R^2) everywhere, so WKS = 1 / (4 pi R^2)
  // exactly for a continuous sphere; the icosphere splits each multiplet slightly.
  const double radius = 1.5;
  const TriangleMesh mesh = make_icosphere(radius, 3);
  SpectrumOptions options;
  options.num_eigenpairs = 49;  // complete multiplets l = 0..6
  const DescriptorBlock wks = wave_kernel_signature(laplacian_spectrum(mesh, options));
  const double expected = 1.0 / (4.0 * std::numbers::pi * radius * radius);
  CHECK(std::abs(wks.minCoeff() - expected) < 0.05 * expected);
  CHECK(std::abs(wks.maxCoeff() - expected) < 0.05 * expected);

  const double scale = 3.0;
  const TriangleMesh big = transformed(mesh, scale * Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  const DescriptorBlock wks_big = wave_kernel_signature(laplacian_spectrum(big, options));
  CHECK(((wks_big * scale * scale - wks).cwiseAbs().array() / wks.array()).maxCoeff() < kRawAgreement);
}

TEST_CASE("WKS needs two nonzero eigenvalues", "[descriptors][wks]") {
  Eigen::VectorXd eigenvalues(2);
  eigenvalues << 0.0, 3.0;
  CHECK_THROWS_AS(wks_energies(eigenvalues), Error);
}
