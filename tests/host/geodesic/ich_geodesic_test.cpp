// ICH geodesics against analytic truths: the plane, the unrolled cylinder and
// cone, the sphere under refinement, bounds, symmetry, the distance cutoff,
// source angles and traced paths, and awkward input.

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "host/core/error.hpp"
#include "host/geodesic/ich_geodesic.hpp"
#include "host/mesh/mesh_primitives.hpp"
#include "tests/host/geodesic/geodesic_test_support.hpp"

using namespace patchseg;
using patchseg::test::kBoundRelTol;
using patchseg::test::kExactRelTol;
using patchseg::test::rel_diff;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A height field over a jittered grid: curved, with saddles (pseudo-sources) and
// an open boundary.
TriangleMesh make_bumpy(int n, unsigned seed) {
  TriangleMesh mesh = make_plane_grid(n, n, 2.0, 2.0, 0.25, seed);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double x = mesh.vertices(v, 0), y = mesh.vertices(v, 1);
    mesh.vertices(v, 2) = 0.35 * std::sin(3.0 * x) * std::cos(2.5 * y) + 0.1 * x * y;
  }
  return mesh;
}

// Angle from direction a to direction b around +z, in [0, 2 pi).
double ccw_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  double t = std::atan2(a.cross(b).z(), a.dot(b));
  return t < 0 ? t + 2 * kPi : t;
}

// Planar tests need an embedded mesh: a folded (flipped) triangle changes the
// intrinsic metric, so Euclidean distances would no longer be the truth.
int flipped_faces(const TriangleMesh& mesh) {
  int flipped = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.vertex(mesh.faces(f, 0));
    flipped += (mesh.vertex(mesh.faces(f, 1)) - a).cross(mesh.vertex(mesh.faces(f, 2)) - a).z() <= 0;
  }
  return flipped;
}

double circular_diff(double a, double b, double period) {
  const double d = std::fmod(std::abs(a - b), period);
  return std::min(d, period - d);
}

}  // namespace

TEST_CASE("planar distances equal Euclidean distances", "[geodesic]") {
  const TriangleMesh mesh = make_plane_grid(14, 11, 3.0, 2.4, 0.25, 7);
  REQUIRE(flipped_faces(mesh) == 0);
  IchGeodesicSolver solver(mesh);
  GeodesicResult result;
  for (int source = 0; source < mesh.num_vertices(); ++source) {
    solver.compute(source, {}, result);
    double worst = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const double exact = (mesh.vertex(v) - mesh.vertex(source)).norm();
      REQUIRE(std::isfinite(result.distance[v]));
      worst = std::max(worst, rel_diff(result.distance[v], exact, 1e-3));
    }
    INFO("source " << source);
    CHECK(worst <= kExactRelTol);
  }
}

TEST_CASE("cylinder distances equal distances in the unrolled strip", "[geodesic]") {
  const double radius = 1.0, height = 3.0;
  const int around = 24, rings = 12;
  const TriangleMesh mesh = make_cylinder(radius, height, around, rings);
  const double chord = 2 * radius * std::sin(kPi / around);
  IchGeodesicSolver solver(mesh);
  GeodesicResult result;
  // A source on the middle ring and one on the bottom boundary ring.
  for (const int source : {6 * around + 3, 5}) {
    solver.compute(source, {}, result);
    const int sa = source % around, sr = source / around;
    double worst = 0;
    int compared = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const int da = std::abs(v % around - sa);
      const int steps = std::min(da, around - da);
      if (steps > around / 4) continue;  // keep to geodesics that do not wrap
      const double dz = height * (v / around - sr) / rings;
      const double exact = std::hypot(steps * chord, dz);
      worst = std::max(worst, rel_diff(result.distance[v], exact, 1e-3));
      ++compared;
    }
    INFO("source " << source << ", " << compared << " vertices");
    CHECK(worst <= kExactRelTol);
  }
}

TEST_CASE("cone distances equal distances in the unrolled sector", "[geodesic]") {
  // Half-angle pi/6: the cone unrolls to a sector of about pi, so every geodesic
  // between two vertices is a straight segment of the sector.
  const double half_angle = kPi / 6, slant = 2.0;
  const int around = 20, rings = 8;
  const TriangleMesh mesh = make_cone(half_angle, slant, around, rings);
  const double apex_corner = 2 * std::asin(std::sin(half_angle) * std::sin(kPi / around));
  const auto polar = [&](int v) {  // (slant distance, unrolled angle) of a vertex
    if (v == 0) return std::pair<double, int>{0.0, 0};
    return std::pair<double, int>{slant * ((v - 1) / around + 1) / rings, (v - 1) % around};
  };
  IchGeodesicSolver solver(mesh);
  GeodesicResult result;
  for (const int source : {0, 1 + 3 * around + 4, 1 + 7 * around}) {
    solver.compute(source, {}, result);
    const auto [ts, as] = polar(source);
    double worst = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const auto [t, a] = polar(v);
      const int da = std::abs(a - as);
      const double phi = std::min(da, around - da) * apex_corner;
      REQUIRE(phi < kPi);
      const double exact = std::sqrt(std::max(0.0, t * t + ts * ts - 2 * t * ts * std::cos(phi)));
      worst = std::max(worst, rel_diff(result.distance[v], exact, 1e-3));
    }
    INFO("source " << source);
    CHECK(worst <= kExactRelTol);
  }
}

// Does the segment p-q enter the open rectangle [x0, x1] x [y0, y1]? (Liang-Barsky
// clipping against the rectangle shrunk by a hair, so segments along its sides pass.)
bool crosses_open_box(const Eigen::Vector2d& p, const Eigen::Vector2d& q, double x0, double x1, double y0, double y1) {
  const double h = 1e-12;
  double t0 = 0, t1 = 1;
  const Eigen::Vector2d d = q - p;
  const double ps[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double qs[4] = {p.x() - (x0 + h), (x1 - h) - p.x(), p.y() - (y0 + h), (y1 - h) - p.y()};
  for (int i = 0; i < 4; ++i) {
    if (ps[i] == 0) {
      if (qs[i] < 0) return false;
      continue;
    }
    const double t = qs[i] / ps[i];
    if (ps[i] < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 >= t1) return false;
  }
  return true;
}

TEST_CASE("around a hole, distances are shortest paths through its corners", "[geodesic]") {
  // A regular grid over [0, 3]^2 (many rays through vertices) with the cells of
  // [1, 2] x [1.25, 2] removed: boundary vertices at the hole's reflex corners are
  // pseudo-sources that geodesics bend around.
  const int n = 12;
  const double h = 3.0 / n;
  const TriangleMesh grid = make_plane_grid(n, n, 3.0, 3.0);
  const double x0 = 1.0, x1 = 2.0, y0 = 1.25, y1 = 2.0;
  TriangleMesh mesh;
  mesh.vertices = grid.vertices;
  std::vector<Eigen::RowVector3i> kept;
  for (int f = 0; f < grid.num_faces(); ++f) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) centre += grid.vertex(grid.faces(f, k)) / 3.0;
    if (!(centre.x() > x0 && centre.x() < x1 && centre.y() > y0 && centre.y() < y1)) kept.push_back(grid.faces.row(f));
  }
  mesh.faces.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t f = 0; f < kept.size(); ++f) mesh.faces.row(f) = kept[f];
  REQUIRE(mesh.num_faces() < grid.num_faces());
  const std::vector<Eigen::Vector2d> corners = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  const auto exact = [&](const Eigen::Vector2d& s, const Eigen::Vector2d& t) {
    // Dijkstra over {s, corners, t} with the segments that avoid the hole.
    std::vector<Eigen::Vector2d> nodes = {s};
    nodes.insert(nodes.end(), corners.begin(), corners.end());
    nodes.push_back(t);
    std::vector<double> d(nodes.size(), kInf);
    std::vector<char> done(nodes.size(), 0);
    d[0] = 0;
    for (std::size_t iter = 0; iter < nodes.size(); ++iter) {
      std::size_t u = 0;
      double best = kInf;
      for (std::size_t i = 0; i < nodes.size(); ++i)
        if (!done[i] && d[i] < best) best = d[u = i];
      done[u] = 1;
      for (std::size_t i = 0; i < nodes.size(); ++i)
        if (!done[i] && !crosses_open_box(nodes[u], nodes[i], x0, x1, y0, y1))
          d[i] = std::min(d[i], d[u] + (nodes[u] - nodes[i]).norm());
    }
    return d.back();
  };
  IchGeodesicSolver solver(mesh);
  GeodesicResult result;
  const int hole_corner = static_cast<int>(std::lround(y0 / h)) * (n + 1) + static_cast<int>(std::lround(x0 / h));
  for (const int source : {n + 1 + 5, (n + 1) * n + 6, (n + 1) * 7 + 11, hole_corner}) {
    solver.compute(source, {}, result);
    const Eigen::Vector2d s = mesh.vertex(source).head<2>();
    double worst = 0;
    int bent = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const Eigen::Vector2d t = mesh.vertex(v).head<2>();
      if (t.x() > x0 && t.x() < x1 && t.y() > y0 && t.y() < y1) continue;  // removed with the hole
      const double truth = exact(s, t);
      bent += truth > (t - s).norm() + 1e-9;
      worst = std::max(worst, rel_diff(result.distance[v], truth, 1e-3));
      if (v % 5 == 0) CHECK(rel_diff(test::polyline_length(solver.trace_path(v)), truth, 1e-3) <= kExactRelTol);
    }
    INFO("source " << source << ", " << bent << " vertices behind the hole");
    CHECK(bent > 0);
    CHECK(worst <= kExactRelTol);
  }
}

TEST_CASE("sphere distances converge to great-circle distances", "[geodesic]") {
  const double radius = 1.5;
  double previous = kInf;
  for (int level = 1; level <= 4; ++level) {
    const TriangleMesh mesh = make_icosphere(radius, level);
    const GeodesicResult result = ich_geodesic(mesh, 0);
    double worst = 0;
    for (int v = 1; v < mesh.num_vertices(); ++v) {
      const Eigen::Vector3d a = mesh.vertex(0).normalized(), b = mesh.vertex(v).normalized();
      const double exact = radius * std::acos(std::clamp(a.dot(b), -1.0, 1.0));
      worst = std::max(worst, std::abs(result.distance[v] - exact) / exact);
    }
    INFO("level " << level << " worst relative error " << worst);
    CHECK(worst < previous);
    CHECK(worst < 0.05);
    previous = worst;
  }
}

TEST_CASE("distances lie between the chord and the edge-graph distance", "[geodesic]") {
  for (const TriangleMesh& mesh : {make_bumpy(16, 3), make_icosphere(1.0, 3)}) {
    IchGeodesicSolver solver(mesh);
    GeodesicResult result;
    for (const int source : {0, mesh.num_vertices() / 2, mesh.num_vertices() / 3 + 1}) {
      solver.compute(source, {}, result);
      const std::vector<double> graph = test::edge_dijkstra(mesh, source);
      for (int v = 0; v < mesh.num_vertices(); ++v) {
        const double chord = (mesh.vertex(v) - mesh.vertex(source)).norm();
        INFO("source " << source << " vertex " << v);
        REQUIRE(result.distance[v] >= chord * (1 - kBoundRelTol));
        REQUIRE(result.distance[v] <= graph[v] * (1 + kBoundRelTol));
      }
    }
  }
}

TEST_CASE("distances are symmetric", "[geodesic]") {
  for (const TriangleMesh& mesh : {make_bumpy(14, 5), make_icosphere(1.0, 2)}) {
    IchGeodesicSolver solver(mesh);
    GeodesicResult from_a, from_b;
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> pick(0, mesh.num_vertices() - 1);
    for (int trial = 0; trial < 12; ++trial) {
      const int a = pick(rng), b = pick(rng);
      solver.compute(a, {}, from_a);
      solver.compute(b, {}, from_b);
      INFO("pair " << a << ", " << b);
      CHECK(rel_diff(from_a.distance[b], from_b.distance[a], 1e-3) <= kExactRelTol);
    }
  }
}

TEST_CASE("max_distance reaches exactly the vertices within it", "[geodesic]") {
  const TriangleMesh mesh = make_bumpy(18, 9);
  IchGeodesicSolver solver(mesh);
  GeodesicResult full, cut;
  const int source = mesh.num_vertices() / 2 + 3;
  solver.compute(source, {}, full);
  for (const double radius : {0.0, 0.3, 0.9, 1.7}) {
    GeodesicOptions options;
    options.max_distance = radius;
    solver.compute(source, options, cut);
    int reached = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      INFO("radius " << radius << " vertex " << v << " full distance " << full.distance[v]);
      if (full.distance[v] <= radius) {
        ++reached;
        REQUIRE(cut.distance[v] == Approx(full.distance[v]).epsilon(1e-12).margin(1e-15));
        if (v != source) REQUIRE(std::isfinite(cut.source_angle[v]));
      } else {
        REQUIRE(cut.distance[v] == kInf);
        REQUIRE(std::isnan(cut.source_angle[v]));
      }
    }
    CHECK(reached >= 1);
  }
}

TEST_CASE("source angles on a plane are the directions of the vertices", "[geodesic]") {
  const TriangleMesh mesh = make_plane_grid(12, 12, 2.0, 2.0, 0.25, 4);
  REQUIRE(flipped_faces(mesh) == 0);
  const MeshTopology topo = build_topology(mesh);
  IchGeodesicSolver solver(mesh);
  GeodesicResult result;
  for (const int source : {13 * 6 + 6, 13 * 3 + 9, 13 * 10 + 2}) {
    solver.compute(source, {}, result);
    CHECK(result.total_angle == Approx(2 * kPi).epsilon(1e-12));
    // Reference axis: the lowest-index incident face, from the source to its next corner.
    const int f0 = *topo.vertex_faces.row_begin(source);
    int next = -1;
    for (int k = 0; k < 3; ++k)
      if (mesh.faces(f0, k) == source) next = mesh.faces(f0, (k + 1) % 3);
    const Eigen::Vector3d axis = mesh.vertex(next) - mesh.vertex(source);
    double worst = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if (v == source) {
        CHECK(std::isnan(result.source_angle[v]));
        continue;
      }
      const double expected = ccw_angle(axis, mesh.vertex(v) - mesh.vertex(source));
      REQUIRE(result.source_angle[v] >= 0);
      REQUIRE(result.source_angle[v] < result.total_angle);
      worst = std::max(worst, circular_diff(result.source_angle[v], expected, 2 * kPi));
    }
    INFO("source " << source);
    CHECK(worst <= 1e-9);
  }
}

TEST_CASE("source angles follow the true geodesic through pseudo-sources", "[geodesic]") {
  // On the bumpy surface the angle of a vertex must equal the direction of the
  // first segment of its traced path, measured in the source's unfolded fan.
  const TriangleMesh mesh = make_bumpy(14, 8);
  IchGeodesicSolver solver(mesh);
  GeodesicResult result;
  const int source = 15 * 7 + 7;
  solver.compute(source, {}, result);
  const MeshTopology topo = build_topology(mesh);
  // Unfold the source's fan: each incident face gets the angle where it starts.
  std::vector<std::pair<int, double>> fan;  // (face, start angle), counter-clockwise
  int face = *topo.vertex_faces.row_begin(source);
  double start = 0;
  for (int step = 0; step < topo.vertex_faces.row_size(source); ++step) {
    fan.push_back({face, start});
    int k = 0;
    while (mesh.faces(face, k) != source) ++k;
    const int next = mesh.faces(face, (k + 1) % 3), prev = mesh.faces(face, (k + 2) % 3);
    const Eigen::Vector3d a = mesh.vertex(next) - mesh.vertex(source), b = mesh.vertex(prev) - mesh.vertex(source);
    start += std::atan2(a.cross(b).norm(), a.dot(b));
    const int e = topo.face_edges(face, (k + 2) % 3);
    const int* ef = topo.edge_faces.row_begin(e);
    face = ef[0] == face ? ef[1] : ef[0];
  }
  REQUIRE(start == Approx(result.total_angle).epsilon(1e-12));
  int checked = 0;
  for (int v = 0; v < mesh.num_vertices(); v += 3) {
    if (v == source) continue;
    const std::vector<Eigen::Vector3d> path = solver.trace_path(v);
    REQUIRE(path.size() >= 2);
    const Eigen::Vector3d last = path[path.size() - 2] - mesh.vertex(source);
    // The face holding the last segment: the one whose corner contains it.
    double expected = -1;
    for (const auto& [f, s] : fan) {
      int k = 0;
      while (mesh.faces(f, k) != source) ++k;
      const Eigen::Vector3d a = mesh.vertex(mesh.faces(f, (k + 1) % 3)) - mesh.vertex(source);
      const Eigen::Vector3d b = mesh.vertex(mesh.faces(f, (k + 2) % 3)) - mesh.vertex(source);
      const Eigen::Vector3d n = a.cross(b).normalized();
      const double ta = std::atan2(a.cross(last).dot(n), a.dot(last));
      const double corner = std::atan2(a.cross(b).norm(), a.dot(b));
      if (std::abs(last.dot(n)) < 1e-9 * last.norm() && ta >= -1e-9 && ta <= corner + 1e-9) expected = s + ta;
    }
    REQUIRE(expected >= -1e-9);
    INFO("vertex " << v);
    CHECK(circular_diff(result.source_angle[v], expected, result.total_angle) <= 1e-7);
    ++checked;
  }
  CHECK(checked > 50);
}

TEST_CASE("traced paths run from target to source with the geodesic length", "[geodesic]") {
  for (const TriangleMesh& mesh : {make_bumpy(12, 2), make_icosphere(1.0, 3), make_cone(kPi / 5, 1.5, 16, 6),
                                   make_plane_grid(9, 9, 1.0, 1.0, 0.25, 3)}) {
    IchGeodesicSolver solver(mesh);
    GeodesicResult result;
    const int source = mesh.num_vertices() / 2;
    solver.compute(source, {}, result);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const std::vector<Eigen::Vector3d> path = solver.trace_path(v);
      INFO("vertex " << v << " of " << mesh.num_vertices());
      REQUIRE(!path.empty());
      REQUIRE((path.front() - mesh.vertex(v)).norm() == 0);
      REQUIRE((path.back() - mesh.vertex(source)).norm() == 0);
      REQUIRE(rel_diff(test::polyline_length(path), result.distance[v], 1e-3) <= kExactRelTol);
    }
  }
}

TEST_CASE("the solver reuses its buffers without changing results", "[geodesic]") {
  const TriangleMesh mesh = make_bumpy(12, 6);
  IchGeodesicSolver solver(mesh);
  GeodesicResult reused;
  GeodesicOptions cut;
  cut.max_distance = 0.5;
  for (const int source : {3, 77, 3, 120}) {
    solver.compute(source, source == 77 ? cut : GeodesicOptions{}, reused);
    const GeodesicResult fresh = ich_geodesic(mesh, source, source == 77 ? cut : GeodesicOptions{});
    CHECK(reused.source == source);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      REQUIRE(reused.distance[v] == fresh.distance[v]);
      REQUIRE((reused.source_angle[v] == fresh.source_angle[v] ||
               (std::isnan(reused.source_angle[v]) && std::isnan(fresh.source_angle[v]))));
    }
  }
}

TEST_CASE("separate components stay unreached", "[geodesic]") {
  TriangleMesh a = make_plane_grid(4, 4, 1.0, 1.0);
  TriangleMesh b = make_icosphere(0.5, 1);
  TriangleMesh mesh;
  mesh.vertices.resize(a.num_vertices() + b.num_vertices() + 1, 3);
  mesh.vertices << a.vertices, b.vertices, Eigen::RowVector3d(9, 9, 9);  // the last vertex is isolated
  mesh.faces.resize(a.num_faces() + b.num_faces(), 3);
  mesh.faces << a.faces, (b.faces.array() + a.num_vertices()).matrix();
  const GeodesicResult result = ich_geodesic(mesh, 0);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    INFO("vertex " << v);
    if (v < a.num_vertices()) {
      CHECK(result.distance[v] == Approx((mesh.vertex(v) - mesh.vertex(0)).norm()).epsilon(1e-9));
    } else {
      CHECK(result.distance[v] == kInf);
      CHECK(std::isnan(result.source_angle[v]));
    }
  }
  const GeodesicResult isolated = ich_geodesic(mesh, mesh.num_vertices() - 1);
  CHECK(isolated.distance[mesh.num_vertices() - 1] == 0);
  CHECK(isolated.distance[0] == kInf);
  CHECK(isolated.total_angle == 0);
}

TEST_CASE("zero-area faces and non-manifold edges give finite, bounded distances", "[geodesic]") {
  // A square grid with a collapsed (collinear) triangle glued on one edge and
  // an extra fin sharing another edge (three faces on one edge).
  TriangleMesh mesh = make_plane_grid(5, 5, 1.0, 1.0, 0.2, 5);
  const int nv = mesh.num_vertices();
  Positions vertices(nv + 2, 3);
  vertices << mesh.vertices, Eigen::RowVector3d(0.5, -0.0, 0.0), Eigen::RowVector3d(0.5, 0.6, 0.8);
  Triangles faces(mesh.num_faces() + 2, 3);
  // Vertex nv lies on the bottom edge between vertices 2 and 3 (x = 0.4, 0.6): zero area.
  vertices(nv, 0) = 0.5;
  faces << mesh.faces, Eigen::RowVector3i(3, 2, nv), Eigen::RowVector3i(8, 14, nv + 1);
  mesh.vertices = vertices;
  mesh.faces = faces;
  IchGeodesicSolver solver(mesh);
  GeodesicResult result;
  for (const int source : {0, nv, nv + 1, 20}) {
    solver.compute(source, {}, result);
    const std::vector<double> graph = test::edge_dijkstra(mesh, source);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      INFO("source " << source << " vertex " << v);
      REQUIRE(std::isfinite(result.distance[v]));
      REQUIRE(result.distance[v] >= (mesh.vertex(v) - mesh.vertex(source)).norm() * (1 - kBoundRelTol));
      REQUIRE(result.distance[v] <= graph[v] * (1 + kBoundRelTol));
      if (v != source) REQUIRE(!std::isnan(result.source_angle[v]));
      for (const Eigen::Vector3d& p : solver.trace_path(v)) REQUIRE(p.allFinite());
    }
  }
}

TEST_CASE("an out-of-range source or target throws", "[geodesic]") {
  const TriangleMesh mesh = make_plane_grid(2, 2, 1.0, 1.0);
  IchGeodesicSolver solver(mesh);
  GeodesicResult result;
  CHECK_THROWS_AS(solver.trace_path(0), Error);
  CHECK_THROWS_AS(solver.compute(-1, {}, result), Error);
  CHECK_THROWS_AS(solver.compute(mesh.num_vertices(), {}, result), Error);
  solver.compute(0, {}, result);
  CHECK_THROWS_AS(solver.trace_path(mesh.num_vertices()), Error);
}
