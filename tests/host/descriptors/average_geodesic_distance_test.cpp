#include "host/descriptors/average_geodesic_distance.hpp"

#include <omp.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "tests/host/descriptors/descriptor_test_support.hpp"

using namespace patchseg;
using namespace patchseg::test;

namespace {

double mean_relative_error(const VertexData<double>& approx, const VertexData<double>& exact) {
  double sum = 0.0;
  for (std::size_t v = 0; v < exact.size(); ++v) sum += std::abs(approx[v] - exact[v]) / exact[v];
  return sum / static_cast<double>(exact.size());
}

}  // namespace

TEST_CASE("the AGD of a sphere is pi R / 2", "[descriptors][agd]") {
  const double radius = 1.7;
  const TriangleMesh mesh = make_icosphere(radius, 3);
  AgdOptions exact;
  exact.num_sources = 0;
  const AverageGeodesicDistance a = average_geodesic_distance(mesh, exact);
  REQUIRE(static_cast<int>(a.sources.size()) == mesh.num_vertices());
  const double expected = std::numbers::pi * radius / 2;
  for (double d : a.distance) CHECK(std::abs(d - expected) < kSphereAgd * expected);
  const AverageGeodesicDistance q = average_geodesic_distance(mesh);  // 32 sources
  CHECK(q.sources.size() == 32);
  CHECK(mean_relative_error(q.distance, a.distance) < kAgdQuadrature);
}

TEST_CASE("farthest-point AGD is within 1% of the exact value", "[descriptors][agd]") {
  const TriangleMesh mesh = make_bent_ellipsoid(3);  // 642 vertices
  AgdOptions exact_options;
  exact_options.num_sources = 0;
  const AverageGeodesicDistance exact = average_geodesic_distance(mesh, exact_options);
  const AverageGeodesicDistance approx = average_geodesic_distance(mesh);
  const double error = mean_relative_error(approx.distance, exact.distance);
  INFO("mean relative error with the default 32 sources: " << error);
  CHECK(error < kAgdQuadrature);
  // The cells partition the surface.
  double cells = 0.0, area = 0.0;
  for (double a : approx.cell_area) cells += a;
  for (double a : exact.cell_area) area += a;
  CHECK(cells == Approx(area).epsilon(1e-12));
  // Sources are distinct.
  std::vector<int> sorted = approx.sources;
  std::sort(sorted.begin(), sorted.end());
  CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
}

TEST_CASE("AGD is taken per connected component", "[descriptors][agd]") {
  const TriangleMesh mesh =
      merge_meshes(make_icosphere(1.0, 2),
                   transformed(make_icosphere(2.0, 2), Eigen::Matrix3d::Identity(), Eigen::Vector3d(10, 0, 0)));
  AgdOptions options;
  options.num_sources = 0;
  const AverageGeodesicDistance exact = average_geodesic_distance(mesh, options);
  const int half = mesh.num_vertices() / 2;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double radius = v < half ? 1.0 : 2.0;
    // 162-vertex icospheres: polyhedral geodesics are 0.9 % shorter than the sphere's.
    CHECK(std::abs(exact.distance[v] - std::numbers::pi * radius / 2) < 0.015 * radius);
  }
  options.num_sources = 32;
  const AverageGeodesicDistance approx = average_geodesic_distance(mesh, options);
  CHECK(mean_relative_error(approx.distance, exact.distance) < kAgdQuadrature);
  int first = 0;
  for (int s : approx.sources) first += s < half;
  // Farthest-point sampling spreads sources by area: the small sphere has 1/5 of it.
  CHECK(first >= 3);
  CHECK(first <= 10);
}

TEST_CASE("AGD does not depend on the number of threads", "[descriptors][agd]") {
  const TriangleMesh mesh = make_bent_ellipsoid(2);
  AgdOptions options;
  options.num_sources = 20;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const AverageGeodesicDistance one = average_geodesic_distance(mesh, options);
  omp_set_num_threads(std::max(2, threads));
  const AverageGeodesicDistance many = average_geodesic_distance(mesh, options);
  omp_set_num_threads(threads);
  CHECK(one.distance == many.distance);
  CHECK(one.sources == many.sources);
}
