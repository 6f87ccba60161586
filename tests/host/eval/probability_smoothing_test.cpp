#include "host/eval/probability_smoothing.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "host/core/error.hpp"
#include "host/mesh/mesh_primitives.hpp"

using namespace patchseg;

namespace {

// Two classes on a plane grid: class 1 left of x = 0.5, class 0 right of it,
// each vertex fully sure.
VertexProbabilities split_plane(const TriangleMesh& mesh) {
  VertexProbabilities p(static_cast<std::size_t>(mesh.num_vertices()), 2);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const bool left = mesh.vertices(v, 0) < 0.5;
    p(v, 0) = left ? 0.0f : 1.0f;
    p(v, 1) = left ? 1.0f : 0.0f;
  }
  return p;
}

}  // namespace

TEST_CASE("smoothing: zero iterations and constant fields change nothing", "[eval][smoothing]") {
  const TriangleMesh mesh = make_plane_grid(9, 9, 1.0, 1.0);
  VertexProbabilities p = split_plane(mesh);
  const VertexProbabilities original = p;
  smooth_vertex_probabilities(mesh, p, 0);
  CHECK(p == original);
  VertexProbabilities constant(static_cast<std::size_t>(mesh.num_vertices()), 2);
  for (std::size_t v = 0; v < constant.rows(); ++v) {
    constant(v, 0) = 0.3f;
    constant(v, 1) = 0.7f;
  }
  smooth_vertex_probabilities(mesh, constant, 5);
  for (std::size_t v = 0; v < constant.rows(); ++v) {
    CHECK(constant(v, 0) == Approx(0.3f));
    CHECK(constant(v, 1) == Approx(0.7f));
  }
}

TEST_CASE("smoothing: a lone wrong vertex is outvoted, a straight boundary stays", "[eval][smoothing]") {
  const TriangleMesh mesh = make_plane_grid(9, 9, 1.0, 1.0);
  VertexProbabilities p = split_plane(mesh);
  // The interior vertex nearest (0.125, 0.5), deep in class 1, says class 0.
  int lone = 0;
  double nearest = 1e9;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double d = std::hypot(mesh.vertices(v, 0) - 0.125, mesh.vertices(v, 1) - 0.5);
    if (d < nearest) nearest = d, lone = v;
  }
  p(lone, 0) = 1.0f;
  p(lone, 1) = 0.0f;
  // One iteration ties it (half its own, half its unanimous neighbours'); two outvote it.
  smooth_vertex_probabilities(mesh, p, 2);
  CHECK(p.argmax(lone) == 1);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    INFO("vertex " << v);
    CHECK(p(v, 0) + p(v, 1) == Approx(1.0f));
    // Away from the boundary column (x = 0.5) every vertex keeps its side.
    if (std::abs(mesh.vertices(v, 0) - 0.5) > 0.2) CHECK(p.argmax(v) == (mesh.vertices(v, 0) < 0.5 ? 1 : 0));
  }
}

TEST_CASE("smoothing: row counts and iterations are checked", "[eval][smoothing]") {
  const TriangleMesh mesh = make_plane_grid(3, 3, 1.0, 1.0);
  VertexProbabilities p(static_cast<std::size_t>(mesh.num_vertices()), 2);
  VertexProbabilities short_p(static_cast<std::size_t>(mesh.num_vertices()) - 1, 2);
  CHECK_THROWS_AS(smooth_vertex_probabilities(mesh, short_p, 1), Error);
  CHECK_THROWS_AS(smooth_vertex_probabilities(mesh, p, -1), Error);
  FaceProbabilities q(static_cast<std::size_t>(mesh.num_faces()), 2);
  FaceProbabilities long_q(static_cast<std::size_t>(mesh.num_faces()) + 1, 2);
  CHECK_THROWS_AS(smooth_face_probabilities(mesh, long_q, 1), Error);
  CHECK_THROWS_AS(smooth_face_probabilities(mesh, q, -1), Error);
}

TEST_CASE("face smoothing weighs each neighbour by the edge it shares", "[eval][smoothing]") {
  // A centre triangle (0, 1, 2) with edges of length 4, sqrt(17) and 1, and
  // one triangle across each edge; three classes, each outer face sure of its
  // own, the centre of none.
  TriangleMesh mesh;
  mesh.vertices.resize(6, 3);
  mesh.vertices << 0, 0, 0, 4, 0, 0, 0, 1, 0, 2, -1, 0, 3, 2, 0, -1, 0.5, 0;
  mesh.faces.resize(4, 3);
  mesh.faces << 0, 1, 2, 1, 0, 3, 2, 1, 4, 0, 2, 5;
  FaceProbabilities p({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, 3);
  smooth_face_probabilities(mesh, p, 1);
  const double total = 4.0 + std::sqrt(17.0) + 1.0;
  CHECK(p(0, 0) == Approx(0.5 * 4.0 / total));
  CHECK(p(0, 1) == Approx(0.5 * std::sqrt(17.0) / total));
  CHECK(p(0, 2) == Approx(0.5 * 1.0 / total));
  // An outer face has the centre alone for a neighbour: half its own, half the centre's (zeros).
  CHECK(p(1, 0) == Approx(0.5));
  CHECK(p(1, 1) == Approx(0.0));
  // Zero iterations leave the rows, a constant field stays constant.
  FaceProbabilities constant({0.2f, 0.3f, 0.5f, 0.2f, 0.3f, 0.5f, 0.2f, 0.3f, 0.5f, 0.2f, 0.3f, 0.5f}, 3);
  const FaceProbabilities original = constant;
  smooth_face_probabilities(mesh, constant, 0);
  CHECK(constant == original);
  smooth_face_probabilities(mesh, constant, 7);
  for (std::size_t i = 0; i < constant.values().size(); ++i)
    CHECK(constant.values()[i] == Approx(original.values()[i]));
}

TEST_CASE("face smoothing: a lone wrong face is outvoted, faces around a non-manifold edge all meet",
          "[eval][smoothing]") {
  const TriangleMesh plane = make_plane_grid(9, 9, 1.0, 1.0);
  FaceProbabilities p(static_cast<std::size_t>(plane.num_faces()), 2);
  for (int f = 0; f < plane.num_faces(); ++f) p(f, 1) = 1.0f;
  const int lone = plane.num_faces() / 2;
  p(lone, 0) = 1.0f;
  p(lone, 1) = 0.0f;
  smooth_face_probabilities(plane, p, 2);
  for (int f = 0; f < plane.num_faces(); ++f) {
    INFO("face " << f);
    CHECK(p(f, 0) + p(f, 1) == Approx(1.0f));
    CHECK(p.argmax(f) == 1);
  }
  // Three triangles on the edge (0, 1): each has the other two as neighbours.
  TriangleMesh fin;
  fin.vertices.resize(5, 3);
  fin.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  fin.faces.resize(3, 3);
  fin.faces << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  FaceProbabilities q({1, 0, 0, 1, 0, 1}, 2);
  smooth_face_probabilities(fin, q, 1);
  CHECK(q(0, 0) == Approx(0.5f));
  CHECK(q(0, 1) == Approx(0.5f));
  CHECK(q(1, 0) == Approx(0.25f));
  CHECK(q(1, 1) == Approx(0.75f));
}
