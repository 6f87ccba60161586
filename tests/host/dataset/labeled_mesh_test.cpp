#include "host/dataset/labeled_mesh.hpp"

#include <catch2/catch.hpp>

#include "host/core/error.hpp"
#include "tests/host/dataset/dataset_fixtures.hpp"

using patchseg::LabelKind;
using patchseg::test::find_entry;
using patchseg::test::fixture_dataset;

TEST_CASE("MeshCNN entries: faces and vertices from edge labels", "[dataset][labeled_mesh]") {
  const auto index = patchseg::index_dataset(fixture_dataset("meshcnn"));
  SECTION("tetrahedron: edges to vertex 3 are labelled 1, the others 5") {
    const auto* entry = find_entry(index, "tetra");
    REQUIRE(entry != nullptr);
    const auto labeled = patchseg::load_labeled_mesh(*entry);
    CHECK(labeled.source_kind == LabelKind::kEdge);
    CHECK(labeled.face_labels.values() == std::vector<int>{5, 1, 1, 1});
    // Face-area rule: every vertex touches more area of label 1.
    CHECK(labeled.vertex_labels.values() == std::vector<int>{1, 1, 1, 1});
    patchseg::LabelTransferOptions by_edges;
    by_edges.vertex_rule = patchseg::VertexLabelRule::kEdgeLengthMajority;
    CHECK(patchseg::load_labeled_mesh(*entry, by_edges).vertex_labels.values() == std::vector<int>{5, 5, 5, 1});
  }
  SECTION("octahedron: edges to the bottom vertex are labelled 7, the others 6") {
    const auto* entry = find_entry(index, "shrec__16");
    REQUIRE(entry != nullptr);
    const auto labeled = patchseg::load_labeled_mesh(*entry);
    CHECK(labeled.face_labels.values() == std::vector<int>{6, 6, 6, 6, 7, 7, 7, 7});
    // Equator vertices touch equal areas of 6 and 7 in equal numbers: the smaller label.
    CHECK(labeled.vertex_labels.values() == std::vector<int>{6, 6, 6, 6, 6, 7});
    CHECK(labeled.num_file_faces == 8);
  }
}

TEST_CASE("Maron entries: one label per file face, shared by a subset", "[dataset][labeled_mesh]") {
  const auto index = patchseg::index_dataset(fixture_dataset("maron"));
  SECTION("a quad's label goes to both of its triangles") {
    const auto labeled = patchseg::load_labeled_mesh(*find_entry(index, "adobe__ToonA"));
    CHECK(labeled.num_file_faces == 5);
    REQUIRE(labeled.mesh.input.num_faces() == 6);
    CHECK(labeled.face_labels.values() == std::vector<int>{5, 5, 1, 1, 2, 2});
    CHECK(labeled.vertex_labels[4] == 1);  // apex: sides of 1 and 2 of equal area, smaller label
    CHECK(labeled.vertex_labels[0] == 5);  // base corner: the base triangles hold the most area
  }
  SECTION("every mesh of a shared subset gets the same face labels") {
    const auto a = patchseg::load_labeled_mesh(*find_entry(index, "faust__tr_reg_900"));
    const auto b = patchseg::load_labeled_mesh(*find_entry(index, "faust__tr_reg_901"));
    CHECK(a.face_labels.values() == std::vector<int>{6, 6, 6, 6, 7, 7, 7, 7});
    CHECK(a.face_labels == b.face_labels);
    CHECK(a.vertex_labels == b.vertex_labels);
  }
}

TEST_CASE("generic entries: per vertex or per face by line count", "[dataset][labeled_mesh]") {
  using Catch::Matchers::Contains;
  const auto index = patchseg::index_dataset(fixture_dataset("generic"));
  const auto vertex = patchseg::load_labeled_mesh(*find_entry(index, "oct"));
  CHECK(vertex.source_kind == LabelKind::kVertex);
  CHECK(vertex.vertex_labels.values() == std::vector<int>{6, 6, 6, 6, 1, 7});
  // Every face has two equator vertices labelled 6.
  CHECK(vertex.face_labels.values() == std::vector<int>(8, 6));
  const auto face = patchseg::load_labeled_mesh(*find_entry(index, "oct2"));
  CHECK(face.source_kind == LabelKind::kFace);
  CHECK(face.face_labels.values() == std::vector<int>{6, 6, 6, 6, 7, 7, 7, 7});

  // A tetrahedron has 4 vertices and 4 faces: 4 labels need a flag.
  const auto ambiguous = patchseg::index_dataset(fixture_dataset("generic_ambiguous"));
  REQUIRE(ambiguous.entries.size() == 1);
  try {
    patchseg::load_labeled_mesh(ambiguous.entries[0]);
    FAIL("an ambiguous label file was accepted");
  } catch (const patchseg::InputError& e) {
    CHECK_THAT(e.what(), Contains("tet.txt") && Contains("--labels face or --labels vertex"));
  }
  patchseg::DatasetIndexOptions as_faces;
  as_faces.generic_label_kind = LabelKind::kFace;
  const auto forced = patchseg::index_dataset(fixture_dataset("generic_ambiguous"), as_faces);
  const auto tet = patchseg::load_labeled_mesh(forced.entries[0]);
  CHECK(tet.source_kind == LabelKind::kFace);
  CHECK(tet.face_labels.values() == std::vector<int>{1, 2, 3, 4});
}
