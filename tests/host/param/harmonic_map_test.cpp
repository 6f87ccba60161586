#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "host/param/harmonic_map.hpp"
#include "host/param/intrinsic_delaunay.hpp"
#include "host/param/mobius_centering.hpp"
#include "host/patch/patch_topology.hpp"
#include "tests/host/patch/patch_test_support.hpp"

using namespace patchseg;
using test::kGeometryTolerance;

namespace {

Eigen::Vector2d xy(const Eigen::Vector3d& p) { return p.head<2>(); }

Eigen::Matrix2d rotation2(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

}  // namespace

TEST_CASE("the harmonic extension of a linear boundary map is that linear map", "[param]") {
  const TriangleMesh mesh = make_plane_grid(9, 7, 1.3, 1.0, 0.4, 11);
  const PatchTopology topo = analyze_patch_topology(mesh);
  REQUIRE(topo.is_disk());
  Eigen::Matrix2d a;
  a << 2.0, 0.5, -0.3, 1.2;
  const Eigen::Vector2d b(0.25, -0.7);
  auto linear = [&](int v) -> Eigen::Vector2d { return a * xy(mesh.vertex(v)) + b; };

  SECTION("cotangent weights of the mesh's triangles") {
    VertexData<Eigen::Vector2d> values(mesh.num_vertices(), Eigen::Vector2d::Zero());
    for (int v : topo.loops[0]) values[v] = linear(v);
    REQUIRE(harmonic_extension(mesh.num_vertices(), mesh.faces, face_edge_lengths(mesh), topo.loops[0], values));
    for (int v = 0; v < mesh.num_vertices(); ++v) CHECK((values[v] - linear(v)).norm() < kGeometryTolerance);
  }
  SECTION("cotangent weights of the intrinsic Delaunay triangulation") {
    const IntrinsicTriangulation intrinsic = intrinsic_delaunay(mesh);
    CHECK(intrinsic.flips > 0);  // the jittered grid is not Delaunay
    VertexData<Eigen::Vector2d> values(mesh.num_vertices(), Eigen::Vector2d::Zero());
    for (int v : topo.loops[0]) values[v] = linear(v);
    REQUIRE(harmonic_extension(mesh.num_vertices(), intrinsic.faces, intrinsic.lengths, topo.loops[0], values));
    for (int v = 0; v < mesh.num_vertices(); ++v) CHECK((values[v] - linear(v)).norm() < kGeometryTolerance);
  }
}

TEST_CASE("the harmonic map of a planar disk is the disk itself", "[param]") {
  const double radius = 2.0;
  const TriangleMesh mesh = test::make_disk_mesh(5, 16, radius);
  const PatchTopology topo = analyze_patch_topology(mesh);
  REQUIRE(topo.is_disk());
  const std::vector<int>& loop = topo.loops[0];
  // The boundary starts at angle 0: the map is p / R rotated by minus the first boundary vertex's angle.
  const Eigen::Vector2d first = xy(mesh.vertex(loop[0]));
  const Eigen::Matrix2d r = rotation2(-std::atan2(first.y(), first.x()));
  for (HarmonicWeights weights : {HarmonicWeights::kCotangent, HarmonicWeights::kIntrinsicDelaunay}) {
    HarmonicMapOptions options;
    options.weights = weights;
    PlanarMap map;
    REQUIRE(harmonic_map(mesh, loop, 0, options, map));
    CHECK(map.kind == PatchMapKind::kHarmonic);
    CHECK(map.flipped_faces == 0);
    for (int v : loop) CHECK(map.uv[v].norm() == Approx(1.0).epsilon(kGeometryTolerance));
    for (int v = 0; v < mesh.num_vertices(); ++v)
      CHECK((map.uv[v] - r * xy(mesh.vertex(v)) / radius).norm() < kGeometryTolerance);
  }
}

TEST_CASE("boundary vertices are placed by cumulative arc length, counter-clockwise", "[param]") {
  // A square patch: its boundary corners land at multiples of pi / 2 and the
  // map keeps the orientation (no flips) for both weightings.
  const TriangleMesh mesh = make_plane_grid(6, 6, 1.0, 1.0, 0.25, 2);
  const PatchTopology topo = analyze_patch_topology(mesh);
  REQUIRE(topo.is_disk());
  const std::vector<int>& loop = topo.loops[0];
  PlanarMap map;
  REQUIRE(harmonic_map(mesh, loop, -1, {}, map));
  CHECK(map.flipped_faces == 0);
  double length = 0.0;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const double theta = 2.0 * std::numbers::pi * length / 4.0;
    CHECK((map.uv[loop[k]] - Eigen::Vector2d(std::cos(theta), std::sin(theta))).norm() < kGeometryTolerance);
    length += (mesh.vertex(loop[(k + 1) % loop.size()]) - mesh.vertex(loop[k])).norm();
  }
}

TEST_CASE("the Mobius step puts the centre at 0 and keeps the boundary on the circle", "[param]") {
  SECTION("the automorphism itself") {
    const Eigen::Vector2d a(0.3, -0.45);
    CHECK(mobius_disk_map(a, a).norm() < kGeometryTolerance);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
    for (int i = 0; i < 20; ++i) {
      const double t = angle(rng);
      const Eigen::Vector2d z(std::cos(t), std::sin(t));
      CHECK(mobius_disk_map(z, a).norm() == Approx(1.0).epsilon(kGeometryTolerance));
      // Sending -a to 0 undoes it.
      const Eigen::Vector2d inner = 0.7 * z;
      CHECK((mobius_disk_map(mobius_disk_map(inner, a), -a) - inner).norm() < kGeometryTolerance);
    }
  }
  SECTION("on a harmonic map centred on an off-centre vertex") {
    const TriangleMesh mesh = test::make_disk_mesh(5, 16, 1.0);
    const PatchTopology topo = analyze_patch_topology(mesh);
    const int center = 1 + 1 * 16 + 3;  // on ring 2 of 5
    for (HarmonicWeights weights : {HarmonicWeights::kCotangent, HarmonicWeights::kIntrinsicDelaunay}) {
      HarmonicMapOptions options;
      options.weights = weights;
      PlanarMap uncentred, centred;
      REQUIRE(harmonic_map(mesh, topo.loops[0], -1, options, uncentred));
      REQUIRE(uncentred.uv[center].norm() > 0.3);
      REQUIRE(harmonic_map(mesh, topo.loops[0], center, options, centred));
      CHECK(centred.uv[center].norm() == 0.0);
      for (int v : topo.loops[0]) CHECK(centred.uv[v].norm() == Approx(1.0).epsilon(kGeometryTolerance));
      for (int v = 0; v < mesh.num_vertices(); ++v) CHECK(centred.uv[v].norm() <= 1.0 + kGeometryTolerance);
      CHECK(centred.flipped_faces == 0);
    }
  }
  SECTION("a centre on the boundary is refused") {
    const TriangleMesh mesh = test::make_disk_mesh(2, 8, 1.0);
    const PatchTopology topo = analyze_patch_topology(mesh);
    PlanarMap map;
    CHECK_FALSE(harmonic_map(mesh, topo.loops[0], topo.loops[0][2], {}, map));
  }
}

TEST_CASE("flipped triangles are detected by their signed area", "[param]") {
  Triangles faces(3, 3);
  faces << 0, 1, 2, 1, 3, 2, 0, 2, 4;
  VertexData<Eigen::Vector2d> uv(5);
  uv[0] = {0, 0};
  uv[1] = {1, 0};
  uv[2] = {0, 1};
  uv[3] = {1, 1};
  uv[4] = {-1, 0.5};
  CHECK(count_flipped_faces(uv, faces) == 0);
  // Fold vertex 3 over edge 1-2.
  uv[3] = {0.2, 0.2};
  CHECK(count_flipped_faces(uv, faces) == 1);
  // A degenerate triangle counts as folded; one with an undefined corner is skipped.
  uv[4] = {0, 0.5};
  CHECK(count_flipped_faces(uv, faces) == 2);
  uv[4] = {std::nan(""), 0.5};
  CHECK(count_flipped_faces(uv, faces) == 1);
}

TEST_CASE("intrinsic Delaunay harmonic maps of distorted planar patches never fold", "[param]") {
  // Non-negative weights and a convex boundary: Tutte's theorem.
  int checked = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const TriangleMesh mesh = make_plane_grid(7, 5, 3.0, 1.0, 0.4, seed);
    bool valid = true;  // the jittered input itself must not be folded
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const Eigen::Vector3d a = mesh.vertex(mesh.faces(f, 0));
      valid = valid && (mesh.vertex(mesh.faces(f, 1)) - a).cross(mesh.vertex(mesh.faces(f, 2)) - a).z() > 0.0;
    }
    if (!valid) continue;
    ++checked;
    const PatchTopology topo = analyze_patch_topology(mesh);
    PlanarMap map;
    REQUIRE(harmonic_map(mesh, topo.loops[0], -1, {}, map));
    CHECK(map.flipped_faces == 0);
  }
  CHECK(checked >= 10);
}

TEST_CASE("intrinsic Delaunay flips a long diagonal and leaves no negative interior weight", "[param]") {
  SECTION("a thin rhombus") {
    TriangleMesh rhombus;
    rhombus.vertices.resize(4, 3);
    rhombus.vertices << -1, 0, 0, 1, 0, 0, 0, 0.3, 0, 0, -0.3, 0;
    rhombus.faces.resize(2, 3);
    rhombus.faces << 0, 1, 2, 1, 0, 3;
    const IntrinsicTriangulation t = intrinsic_delaunay(rhombus);
    CHECK(t.flips == 1);
    for (int f = 0; f < 2; ++f) {
      // Every face now uses the short diagonal 2-3 (length 0.6).
      bool has_diagonal = false;
      for (int k = 0; k < 3; ++k) {
        const int a = t.faces(f, k), b = t.faces(f, (k + 1) % 3);
        if ((a == 2 && b == 3) || (a == 3 && b == 2)) {
          has_diagonal = true;
          CHECK(t.lengths(f, k) == Approx(0.6).epsilon(kGeometryTolerance));
        }
      }
      CHECK(has_diagonal);
    }
  }
  SECTION("a jittered grid") {
    const TriangleMesh mesh = make_plane_grid(12, 12, 1.0, 1.0, 0.35, 9);  // no folded input face
    const IntrinsicTriangulation t = intrinsic_delaunay(mesh);
    REQUIRE(t.flips > 0);
    // In the plane, intrinsic lengths are Euclidean distances and the faces stay counter-clockwise.
    for (Eigen::Index f = 0; f < t.faces.rows(); ++f) {
      for (int k = 0; k < 3; ++k)
        CHECK(t.lengths(f, k) == Approx((mesh.vertex(t.faces(f, (k + 1) % 3)) - mesh.vertex(t.faces(f, k))).norm())
                                     .epsilon(kGeometryTolerance));
      const Eigen::Vector3d e1 = mesh.vertex(t.faces(f, 1)) - mesh.vertex(t.faces(f, 0));
      const Eigen::Vector3d e2 = mesh.vertex(t.faces(f, 2)) - mesh.vertex(t.faces(f, 0));
      CHECK(e1.cross(e2).z() > 0.0);
    }
    const Eigen::SparseMatrix<double> laplacian = cotangent_laplacian(mesh.num_vertices(), t.faces, t.lengths);
    const PatchTopology topo = analyze_patch_topology(mesh);
    std::vector<char> on_boundary(mesh.num_vertices(), 0);
    for (int v : topo.loops[0]) on_boundary[v] = 1;
    for (int col = 0; col < laplacian.outerSize(); ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator it(laplacian, col); it; ++it)
        if (it.row() != it.col() && !(on_boundary[it.row()] && on_boundary[it.col()]))
          CHECK(it.value() <= kGeometryTolerance);  // off-diagonal = -w_ij
  }
}
