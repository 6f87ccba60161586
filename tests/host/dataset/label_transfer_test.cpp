#include "host/dataset/label_transfer.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "host/core/error.hpp"
#include "host/mesh/loop_subdivision.hpp"
#include "host/mesh/mesh_primitives.hpp"
#include "host/mesh/mesh_simplification.hpp"

namespace {

using patchseg::EdgeData;
using patchseg::FaceData;
using patchseg::SoftLabel;
using patchseg::VertexData;
using patchseg::VertexLabelRule;

// Unit right tetrahedron; MeshCNN edge order of these faces is
// e0 {0,2}, e1 {1,2}, e2 {0,1}, e3 {1,3}, e4 {0,3}, e5 {2,3};
// face edges f0 (e0 e1 e2), f1 (e2 e3 e4), f2 (e4 e5 e0), f3 (e1 e5 e3).
patchseg::TriangleMesh tetrahedron() {
  patchseg::TriangleMesh mesh;
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  mesh.faces.resize(4, 3);
  mesh.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return mesh;
}

SoftLabel score(std::initializer_list<std::pair<int, double>> entries) {
  SoftLabel s{};
  for (const auto& [label, value] : entries) s[static_cast<std::size_t>(label - 1)] = value;
  return s;
}

}  // namespace

TEST_CASE("build_topology gives the MeshCNN edge order the fixtures assume", "[dataset][label_transfer]") {
  const auto topo = patchseg::build_topology(tetrahedron());
  REQUIRE(topo.num_edges() == 6);
  const int expected[6][2] = {{0, 2}, {1, 2}, {0, 1}, {1, 3}, {0, 3}, {2, 3}};
  for (int e = 0; e < 6; ++e) {
    CHECK(topo.edges(e, 0) == expected[e][0]);
    CHECK(topo.edges(e, 1) == expected[e][1]);
  }
  CHECK(topo.face_edges(3, 0) == 1);
  CHECK(topo.face_edges(3, 1) == 5);
  CHECK(topo.face_edges(3, 2) == 3);
}

TEST_CASE("a face takes the label two of its edges share", "[dataset][label_transfer]") {
  const auto mesh = tetrahedron();
  const auto topo = patchseg::build_topology(mesh);
  const EdgeData<int> edges(std::vector<int>{5, 5, 5, 1, 1, 1});
  const auto faces = patchseg::face_labels_from_edge_labels(mesh, topo, edges, {});
  CHECK(faces.values() == std::vector<int>{5, 1, 1, 1});
}

TEST_CASE("where a face's three edge labels differ, soft scores decide, then edge length",
          "[dataset][label_transfer]") {
  const auto mesh = tetrahedron();
  const auto topo = patchseg::build_topology(mesh);
  // f0 has edges e0 (label 1, length 1), e1 (label 2, length sqrt 2), e2 (label 3, length 1).
  const EdgeData<int> edges(std::vector<int>{1, 2, 3, 4, 4, 4});
  SECTION("summed soft score") {
    EdgeData<SoftLabel> soft(std::vector<SoftLabel>{score({{1, 0.2}, {3, 0.3}}), score({{2, 0.5}}), score({{3, 0.5}}),
                                                    score({{4, 0.5}}), score({{4, 0.5}}), score({{4, 0.5}})});
    // Sums over f0: label 1: 0.2, label 2: 0.5, label 3: 0.8.
    CHECK(patchseg::face_labels_from_edge_labels(mesh, topo, edges, soft)[0] == 3);
  }
  SECTION("an exact soft tie falls to the longest edge") {
    EdgeData<SoftLabel> soft(std::vector<SoftLabel>{score({{1, 0.5}}), score({{2, 0.5}}), score({{3, 0.5}}),
                                                    score({{4, 0.5}}), score({{4, 0.5}}), score({{4, 0.5}})});
    CHECK(patchseg::face_labels_from_edge_labels(mesh, topo, edges, soft)[0] == 2);
  }
  SECTION("without soft scores, the longest edge") {
    CHECK(patchseg::face_labels_from_edge_labels(mesh, topo, edges, {})[0] == 2);
  }
}

TEST_CASE("vertex labels from edges by length-weighted majority", "[dataset][label_transfer]") {
  const auto mesh = tetrahedron();
  const auto topo = patchseg::build_topology(mesh);
  SECTION("majority by length") {
    // v1 has e1 (5, sqrt 2), e2 (5, 1), e3 (1, sqrt 2): label 5 by 2.41 to 1.41.
    const EdgeData<int> edges(std::vector<int>{5, 5, 5, 1, 1, 1});
    const auto v =
        patchseg::vertex_labels_from_edge_labels(mesh, topo, edges, {}, VertexLabelRule::kEdgeLengthMajority);
    CHECK(v.values() == std::vector<int>{5, 5, 5, 1});
  }
  SECTION("equal lengths: soft score, then the smallest label") {
    // v0 has e0, e2, e4, each of length 1, labelled 2, 3, 4.
    const EdgeData<int> edges(std::vector<int>{2, 6, 3, 6, 4, 6});
    EdgeData<SoftLabel> soft(std::vector<SoftLabel>{score({{2, 0.3}}), score({{6, 0.5}}), score({{3, 0.3}}),
                                                    score({{6, 0.5}}), score({{4, 0.5}}), score({{6, 0.5}})});
    CHECK(patchseg::vertex_labels_from_edge_labels(mesh, topo, edges, soft, VertexLabelRule::kEdgeLengthMajority)[0] ==
          4);
    CHECK(patchseg::vertex_labels_from_edge_labels(mesh, topo, edges, {}, VertexLabelRule::kEdgeLengthMajority)[0] ==
          2);
  }
  SECTION("the face-area rule goes through the face labels") {
    const EdgeData<int> edges(std::vector<int>{5, 5, 5, 1, 1, 1});
    // Faces 5, 1, 1, 1: every vertex sees more area of label 1.
    const auto v = patchseg::vertex_labels_from_edge_labels(mesh, topo, edges, {}, VertexLabelRule::kFaceAreaMajority);
    CHECK(v.values() == std::vector<int>{1, 1, 1, 1});
  }
}

TEST_CASE("vertex labels from faces by area-weighted majority", "[dataset][label_transfer]") {
  // A fan around vertex 0 of faces with areas 2, 0.5, 0.25, 1 and one isolated vertex 5.
  patchseg::TriangleMesh mesh;
  mesh.vertices.resize(6, 3);
  mesh.vertices << 0, 0, 0, 4, 0, 0, 0, 1, 0, -1, 0, 0, 0, -0.5, 0, 3.9, 0.1, 0;
  mesh.faces.resize(4, 3);
  mesh.faces << 0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1;
  const FaceData<int> faces(std::vector<int>{3, 2, 2, 4});
  const auto v = patchseg::vertex_labels_from_face_labels(mesh, faces);
  CHECK(v[0] == 3);  // area 2 of label 3 beats 0.75 of label 2 (two faces) and 1 of label 4
  CHECK(v[1] == 3);  // 2 against 1
  CHECK(v[2] == 3);  // 2 against 0.5
  CHECK(v[3] == 2);
  CHECK(v[4] == 4);  // 1 against 0.25
  CHECK(v[5] == 3);  // isolated: takes the label of its nearest vertex, 1
  SECTION("equal areas: more faces, then the smallest label") {
    patchseg::TriangleMesh square;
    square.vertices.resize(4, 3);
    square.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
    square.faces.resize(2, 3);
    square.faces << 0, 1, 2, 0, 2, 3;
    const auto w = patchseg::vertex_labels_from_face_labels(square, FaceData<int>(std::vector<int>{7, 2}));
    CHECK(w.values() == std::vector<int>{2, 7, 2, 2});
  }
  CHECK_THROWS_AS(patchseg::vertex_labels_from_face_labels(mesh, FaceData<int>(std::vector<int>{1, 2})),
                  patchseg::Error);
  CHECK_THROWS_AS(patchseg::vertex_labels_from_face_labels(mesh, FaceData<int>(std::vector<int>{1, 2, 9, 1})),
                  patchseg::Error);
  SECTION("unlabelled faces (0) do not vote; a vertex of such faces alone stays unlabelled") {
    // Face 0 (area 2) is debris: vertex 0 now goes to label 4 (area 1), vertex 1 to 4,
    // vertex 2 to 2; vertex 5, in no face, takes its nearest vertex's label (1: 4).
    const auto w = patchseg::vertex_labels_from_face_labels(mesh, FaceData<int>(std::vector<int>{0, 2, 2, 4}));
    CHECK(w.values() == std::vector<int>{4, 4, 2, 2, 4, 4});
    patchseg::TriangleMesh two = mesh;
    two.faces.conservativeResize(5, 3);
    two.faces.row(4) << 5, 1, 2;  // vertex 5 on a debris face alone
    const auto d = patchseg::vertex_labels_from_face_labels(two, FaceData<int>(std::vector<int>{3, 2, 2, 4, 0}));
    CHECK(d[5] == patchseg::kUnlabelled);
    CHECK(d[1] == 3);
    CHECK_THROWS_AS(patchseg::vertex_labels_from_face_labels(mesh, FaceData<int>(std::vector<int>{0, 0, 0, 0})),
                    patchseg::Error);
  }
}

TEST_CASE("face labels from vertices: majority, else the widest corner", "[dataset][label_transfer]") {
  patchseg::TriangleMesh mesh;
  mesh.vertices.resize(3, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0;  // right angle at vertex 0
  mesh.faces.resize(1, 3);
  mesh.faces << 1, 2, 0;
  CHECK(patchseg::face_labels_from_vertex_labels(mesh, VertexData<int>(std::vector<int>{4, 6, 8}))[0] == 4);
  CHECK(patchseg::face_labels_from_vertex_labels(mesh, VertexData<int>(std::vector<int>{4, 6, 6}))[0] == 6);
  CHECK(patchseg::face_labels_from_vertex_labels(mesh, VertexData<int>(std::vector<int>{3, 6, 3}))[0] == 3);
}

TEST_CASE("face labels carried to a remeshing by the nearest face", "[dataset][label_transfer]") {
  using namespace patchseg;
  // A plane labelled 1 left of x = 0.5 and 2 right of it, subdivided and
  // simplified back to its vertex count: new triangles, the same surface.
  const TriangleMesh plane = make_plane_grid(12, 12, 1.0, 1.0);
  const TriangleMesh fine = loop_subdivide(plane).mesh;
  const auto side = [](const TriangleMesh& mesh, int f) {
    double x = 0.0;
    for (int k = 0; k < 3; ++k) x += mesh.vertices(mesh.faces(f, k), 0) / 3.0;
    return x;
  };
  FaceData<int> fine_labels(static_cast<std::size_t>(fine.num_faces()));
  for (int f = 0; f < fine.num_faces(); ++f) fine_labels[static_cast<std::size_t>(f)] = side(fine, f) < 0.5 ? 1 : 2;
  const TriangleMesh remeshed = simplify_mesh(fine, plane.num_vertices()).mesh;
  REQUIRE(remeshed.num_faces() > 0);
  const FaceData<int> labels = face_labels_by_nearest_face(fine, fine_labels, remeshed);
  REQUIRE(labels.size() == static_cast<std::size_t>(remeshed.num_faces()));
  int away = 0;
  for (int f = 0; f < remeshed.num_faces(); ++f) {
    const double x = side(remeshed, f);
    if (std::abs(x - 0.5) < 0.1) continue;  // a face straddling the boundary may go either way
    ++away;
    CHECK(labels[static_cast<std::size_t>(f)] == (x < 0.5 ? 1 : 2));
  }
  CHECK(away > remeshed.num_faces() / 2);
  // The same mesh as its own remeshing keeps every label.
  CHECK(face_labels_by_nearest_face(fine, fine_labels, fine).values() == fine_labels.values());
  CHECK_THROWS_AS(face_labels_by_nearest_face(fine, FaceData<int>(3), remeshed), Error);
}
