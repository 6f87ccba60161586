#include "host/descriptors/vertex_curvatures.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "host/geometry/laplace_beltrami.hpp"
#include "tests/host/descriptors/descriptor_test_support.hpp"

using namespace patchseg;
using namespace patchseg::test;

namespace {

struct SphereErrors {
  double mean = 0, gauss = 0, minimal = 0, maximal = 0;  // largest relative errors
};

SphereErrors sphere_errors(double radius, int levels) {
  const VertexCurvatures c = vertex_curvatures(make_icosphere(radius, levels));
  SphereErrors e;
  const double k = 1.0 / radius;
  for (std::size_t v = 0; v < c.mean.size(); ++v) {
    e.mean = std::max(e.mean, std::abs(c.mean[v] - k) / k);
    e.gauss = std::max(e.gauss, std::abs(c.gaussian[v] - k * k) / (k * k));
    e.minimal = std::max(e.minimal, std::abs(c.minimal[v] - k) / k);
    e.maximal = std::max(e.maximal, std::abs(c.maximal[v] - k) / k);
  }
  return e;
}

}  // namespace

TEST_CASE("a sphere of radius R has principal curvatures 1/R", "[descriptors][curvature]") {
  const SphereErrors e = sphere_errors(2.5, 4);
  INFO("mean " << e.mean << " gauss " << e.gauss << " min " << e.minimal << " max " << e.maximal);
  CHECK(e.mean < kSphereCurvature);
  CHECK(e.gauss < kSphereCurvature);
  CHECK(e.minimal < kSphereCurvature);
  CHECK(e.maximal < kSphereCurvature);
}

TEST_CASE("curvature errors on the sphere shrink under refinement", "[descriptors][curvature]") {
  double previous_mean = INFINITY, previous_gauss = INFINITY;
  for (int levels = 2; levels <= 5; ++levels) {  // level 1's H is exact by symmetry
    const SphereErrors e = sphere_errors(1.0, levels);
    INFO("levels " << levels << ": mean " << e.mean << " gauss " << e.gauss);
    CHECK(e.mean < previous_mean);
    CHECK(e.gauss < previous_gauss);
    previous_mean = e.mean;
    previous_gauss = e.gauss;
  }
}

TEST_CASE("mean curvature is positive on a convex outward surface and flips with orientation",
          "[descriptors][curvature]") {
  const TriangleMesh mesh = make_bent_ellipsoid(3);
  const VertexCurvatures out = vertex_curvatures(mesh);
  const VertexCurvatures in = vertex_curvatures(flipped(mesh));
  double mean_h = 0.0;
  for (std::size_t v = 0; v < out.mean.size(); ++v) {
    mean_h += out.mean[v];
    CHECK(in.mean[v] == Approx(-out.mean[v]).margin(1e-12));
    CHECK(in.gaussian[v] == Approx(out.gaussian[v]).margin(1e-12));
    CHECK(out.minimal[v] <= out.maximal[v]);
  }
  CHECK(mean_h > 0.0);
}

TEST_CASE("an open cylinder has curvatures 0 and 1/R inside", "[descriptors][curvature]") {
  const double radius = 1.5;
  for (int around : {48, 96}) {
    const TriangleMesh mesh = make_cylinder(radius, 3.0, around, around / 2);
    const VertexCurvatures c = vertex_curvatures(mesh);
    const double k = 1.0 / radius;
    int interior = 0, boundary = 0;
    for (std::size_t v = 0; v < c.mean.size(); ++v) {
      if (c.extrapolated[v]) {
        ++boundary;
        continue;
      }
      ++interior;
      CHECK(std::abs(c.gaussian[v]) < kCylinderCurvature * k * k);
      CHECK(std::abs(c.mean[v] - 0.5 * k) < kCylinderCurvature * k);
      CHECK(std::abs(c.minimal[v]) < kCylinderCurvature * k);
      CHECK(std::abs(c.maximal[v] - k) < kCylinderCurvature * k);
    }
    CHECK(boundary == 2 * around);
    CHECK(interior == mesh.num_vertices() - 2 * around);
  }
}

TEST_CASE("a plane has zero curvature and its boundary is extrapolated", "[descriptors][curvature]") {
  const TriangleMesh mesh = make_plane_grid(10, 8, 1.0, 1.0, 0.3, 5);
  const VertexCurvatures c = vertex_curvatures(mesh);
  for (std::size_t v = 0; v < c.mean.size(); ++v) {
    CHECK(std::abs(c.mean[v]) < 1e-9);
    CHECK(std::abs(c.gaussian[v]) < 1e-9);
  }
  int extrapolated = 0;
  for (unsigned char e : c.extrapolated) extrapolated += e;
  CHECK(extrapolated == 2 * (10 + 8));
}

TEST_CASE("curvature smoothing follows the surface, not the triangles", "[descriptors][curvature]") {
  // The unit sphere with its vertices slid along the surface: the same
  // surface, irregular triangles, noisy one-ring curvatures.
  TriangleMesh sphere = make_icosphere(1.0, 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.04, 0.04);
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    const Eigen::Vector3d p = sphere.vertex(v) + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
    sphere.vertices.row(v) = p.normalized().transpose();
  }
  const VertexCurvatures raw = vertex_curvatures(sphere);
  CurvatureOptions options;
  options.smoothing_length = 0.2;
  const VertexCurvatures smooth = vertex_curvatures(sphere, options);
  const VertexData<double> mass = laplace_beltrami(sphere).mass;
  auto worst = [](const VertexData<double>& k, double want) {
    double e = 0.0;
    for (const double x : k) e = std::max(e, std::abs(x - want));
    return e;
  };
  auto weighted_sum = [&](const VertexData<double>& k) {
    double s = 0.0;
    for (int v = 0; v < sphere.num_vertices(); ++v) s += mass[v] * k[v];
    return s;
  };
  INFO("H error " << worst(raw.mean, 1.0) << " -> " << worst(smooth.mean, 1.0) << ", K error "
                  << worst(raw.gaussian, 1.0) << " -> " << worst(smooth.gaussian, 1.0));
  CHECK(worst(raw.mean, 1.0) > 0.05);  // the jitter does make the one-ring values noisy
  CHECK(worst(smooth.mean, 1.0) < 0.3 * worst(raw.mean, 1.0));
  CHECK(worst(smooth.gaussian, 1.0) < 0.3 * worst(raw.gaussian, 1.0));
  // Diffusion moves curvature around and keeps its integral.
  CHECK(weighted_sum(smooth.gaussian) == Approx(weighted_sum(raw.gaussian)).epsilon(1e-9));
  CHECK(weighted_sum(smooth.mean) == Approx(weighted_sum(raw.mean)).epsilon(1e-9));

  // A constant curvature stays: the regular icosphere's H is 1/R up to 1e-3.
  const TriangleMesh regular = make_icosphere(2.0, 4);
  const VertexCurvatures flat = vertex_curvatures(regular, options);
  CHECK(worst(flat.mean, 0.5) < 2e-3);
}
