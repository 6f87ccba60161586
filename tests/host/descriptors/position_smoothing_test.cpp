#include "host/descriptors/position_smoothing.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "host/core/error.hpp"
#include "host/descriptors/vertex_curvatures.hpp"
#include "host/mesh/mesh_perturbation.hpp"
#include "host/mesh/mesh_primitives.hpp"

using namespace patchseg;

namespace {

// Root mean square of |p| - R over the vertices: how far they are from the sphere.
double radial_rms(const Positions& x, double radius) {
  double sum = 0.0;
  for (int v = 0; v < x.rows(); ++v) sum += std::pow(x.row(v).norm() - radius, 2);
  return std::sqrt(sum / static_cast<double>(x.rows()));
}

double mean_radius(const Positions& x) {
  double sum = 0.0;
  for (int v = 0; v < x.rows(); ++v) sum += x.row(v).norm();
  return sum / static_cast<double>(x.rows());
}

// A unit icosphere (2562 vertices) with normal noise of 0.5% of its diagonal.
TriangleMesh noisy_sphere() {
  MeshPerturbationOptions noise;
  noise.noise = 0.005;
  return perturb_mesh(make_icosphere(1.0, 4), noise, 3).mesh;
}

}  // namespace

TEST_CASE("Taubin smoothing damps normal noise and keeps the size", "[descriptors][taubin]") {
  const TriangleMesh noisy = noisy_sphere();
  const MeshTopology topology = build_topology(noisy);
  const double before = radial_rms(noisy.vertices, 1.0);
  CHECK(before == Approx(0.005 * 2.0 * std::sqrt(3.0)).epsilon(0.05));
  TaubinOptions options;
  options.steps = 5;
  const Positions smoothed = taubin_smoothed_positions(noisy, topology, options);
  INFO("radial rms " << before << " -> " << radial_rms(smoothed, mean_radius(smoothed)));
  CHECK(radial_rms(smoothed, mean_radius(smoothed)) < 0.5 * before);
  // lambda|mu pairs barely shrink the sphere (plain Laplacian steps would).
  CHECK(mean_radius(smoothed) == Approx(1.0).epsilon(0.01));
  TaubinOptions lambda_only = options;
  lambda_only.steps = 0;
  CHECK(taubin_smoothed_positions(noisy, topology, lambda_only) == noisy.vertices);
  CHECK_THROWS_AS(taubin_smoothed_positions(noisy, topology, TaubinOptions{-1}), Error);
  CHECK_THROWS_AS(taubin_smoothed_positions(noisy, topology, TaubinOptions{1, 0.5, -0.4}), Error);
}

TEST_CASE("curvatures of noisy positions come closer to the truth after Taubin steps", "[descriptors][taubin]") {
  const TriangleMesh noisy = noisy_sphere();
  const auto rms_error = [](const VertexData<double>& k, double want) {
    double sum = 0.0;
    for (double x : k) sum += (x - want) * (x - want);
    return std::sqrt(sum / static_cast<double>(k.size()));
  };
  const VertexCurvatures raw = vertex_curvatures(noisy);
  CurvatureOptions options;
  options.taubin_steps = 5;
  const VertexCurvatures smoothed = vertex_curvatures(noisy, options);
  INFO("H rms error " << rms_error(raw.mean, 1.0) << " -> " << rms_error(smoothed.mean, 1.0));
  CHECK(rms_error(raw.mean, 1.0) > 0.5);  // 0.5% of the diagonal is a quarter of an edge here
  CHECK(rms_error(smoothed.mean, 1.0) < 0.3 * rms_error(raw.mean, 1.0));
  CHECK(rms_error(smoothed.gaussian, 1.0) < 0.3 * rms_error(raw.gaussian, 1.0));
  // On the clean sphere the steps change little: H stays 1/R within 2% rms
  // (the uniform weights move the twelve valence-5 vertices most).
  const VertexCurvatures clean = vertex_curvatures(make_icosphere(1.0, 4), options);
  CHECK(rms_error(clean.mean, 1.0) < 0.02);
}
