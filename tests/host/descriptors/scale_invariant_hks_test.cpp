#include "host/descriptors/scale_invariant_hks.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "host/core/error.hpp"
#include "tests/host/descriptors/descriptor_test_support.hpp"

using namespace patchseg;
using namespace patchseg::test;

TEST_CASE("SI-HKS frequency 0 is the log-ratio of the heat at the window's ends", "[descriptors][sihks]") {
  // The differences telescope: |DFT_0| = |log h(t_last) - log h(t_first)|.
  const TriangleMesh mesh = make_bent_ellipsoid(2);
  SpectrumOptions options;
  options.num_eigenpairs = 40;
  const LaplacianSpectrum s = laplacian_spectrum(mesh, options);
  const SiHksOptions hks_options;
  const DescriptorBlock sihks = scale_invariant_hks(s, hks_options);
  REQUIRE(sihks.cols() == 19);
  double area = 0.0;
  for (double m : s.laplacian.mass) area += m;
  const auto heat = [&](int v, double tau) {
    const double t = area * std::pow(hks_options.alpha, tau);
    double h = 0.0;
    for (int k = 0; k < s.eigenvalues.size(); ++k)
      h += std::exp(-std::max(s.eigenvalues[k], 0.0) * t) * s.eigenvectors(v, k) * s.eigenvectors(v, k);
    return h;
  };
  for (int v : {0, 17, mesh.num_vertices() - 1}) {
    const double expected = std::abs(std::log(heat(v, hks_options.tau_max)) - std::log(heat(v, hks_options.tau_min)));
    CHECK(sihks(v, 0) == Approx(expected).epsilon(1e-9));
  }
  CHECK(sihks.allFinite());
  CHECK((sihks.array() >= 0.0).all());
}

TEST_CASE("SI-HKS does not change when the mesh is scaled", "[descriptors][sihks]") {
  const TriangleMesh mesh = make_bent_ellipsoid(2);
  const TriangleMesh big = transformed(mesh, 4.0 * Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 3));
  SpectrumOptions options;
  options.num_eigenpairs = 40;
  const DescriptorBlock a = scale_invariant_hks(laplacian_spectrum(mesh, options));
  const DescriptorBlock b = scale_invariant_hks(laplacian_spectrum(big, options));
  CHECK((a - b).cwiseAbs().maxCoeff() < kRawAgreement * a.cwiseAbs().maxCoeff());
}

TEST_CASE("SI-HKS is nearly constant on a sphere", "[descriptors][sihks]") {
  const TriangleMesh mesh = make_icosphere(1.0, 3);
  SpectrumOptions options;
  options.num_eigenpairs = 49;
  const DescriptorBlock sihks = scale_invariant_hks(laplacian_spectrum(mesh, options));
  for (int f = 0; f < 19; ++f) {
    const double lo = sihks.col(f).minCoeff(), hi = sihks.col(f).maxCoeff();
    CHECK(hi - lo < 0.05 * sihks.maxCoeff());
  }
}

TEST_CASE("SI-HKS rejects a frequency count past Nyquist", "[descriptors][sihks]") {
  const LaplacianSpectrum s = laplacian_spectrum(make_icosphere(1.0, 1));
  SiHksOptions options;
  options.tau_min = 0.0;
  options.tau_max = 1.0;
  options.tau_step = 0.25;  // 5 times, 4 differences: frequencies 0..2
  options.num_frequencies = 4;
  CHECK_THROWS_AS(scale_invariant_hks(s, options), Error);
  options.num_frequencies = 3;
  CHECK(scale_invariant_hks(s, options).cols() == 3);
}
