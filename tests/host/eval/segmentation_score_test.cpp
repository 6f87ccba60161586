#include "host/eval/segmentation_score.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "host/core/error.hpp"
#include "host/dataset/dataset_check.hpp"

namespace {

// Three triangles in z = 0 of areas 0.5, 1.5 and 3 (total 5).
patchseg::TriangleMesh three_triangles(double scale = 1.0) {
  patchseg::TriangleMesh mesh;
  mesh.vertices.resize(5, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 3, 1, 0, 0, 3, 0;
  mesh.vertices *= scale;
  mesh.faces.resize(3, 3);
  mesh.faces << 0, 1, 2, 1, 3, 2, 2, 3, 4;
  return mesh;
}

patchseg::FaceData<int> faces(std::vector<int> labels) { return patchseg::FaceData<int>(std::move(labels)); }

// The three triangles labelled 1 2 2 (vertices 1 1 2 2 2).
patchseg::LabeledMesh labelled_three_triangles() {
  patchseg::LabeledMesh truth;
  truth.entry.name = "three";
  truth.mesh.input = three_triangles();
  truth.face_labels = faces({1, 2, 2});
  truth.vertex_labels = patchseg::VertexData<int>(std::vector<int>{1, 1, 2, 2, 2});
  return truth;
}

constexpr double kTol = 1e-12;  // exact arithmetic up to rounding

}  // namespace

TEST_CASE("hand-computed scores on triangles of unequal area", "[eval][score]") {
  using Catch::Matchers::WithinAbs;
  const auto mesh = three_triangles();
  const auto score = patchseg::score_face_labels(mesh, faces({1, 2, 2}), faces({1, 2, 5}));
  CHECK_THAT(score.area_accuracy, WithinAbs(2.0 / 5.0, kTol));  // (0.5 + 1.5) / 5
  CHECK_THAT(score.face_accuracy, WithinAbs(2.0 / 3.0, kTol));
  CHECK_FALSE(score.vertex_accuracy.has_value());
  CHECK_THAT(score.confusion.area[0][0], WithinAbs(0.1, kTol));
  CHECK_THAT(score.confusion.area[1][1], WithinAbs(0.3, kTol));
  CHECK_THAT(score.confusion.area[1][4], WithinAbs(0.6, kTol));
  CHECK(score.confusion.faces[1][4] == 1);
  CHECK(score.confusion.faces[1][1] == 1);
  CHECK_THAT(score.iou[0], WithinAbs(1.0, kTol));
  CHECK_THAT(score.iou[1], WithinAbs(0.3 / 0.9, kTol));  // label 2: 0.3 / (0.9 + 0.3 - 0.3)
  CHECK_THAT(score.iou[4], WithinAbs(0.0, kTol));        // label 5 predicted, never true
  CHECK(std::isnan(score.iou[7]));                       // label 8 nowhere

  // Islands that touch no part their label may touch (head, hand and torso
  // here: each borders only parts the body keeps it from).
  CHECK_THAT(score.impossible_island_share, WithinAbs(1.0, kTol));
  // Lower arm - hand is allowed, the torso touching the hand alone is not: 3 of 5.
  CHECK_THAT(patchseg::score_face_labels(mesh, faces({1, 2, 2}), faces({3, 2, 5})).impossible_island_share,
             WithinAbs(0.6, kTol));
  CHECK(patchseg::score_face_labels(mesh, faces({1, 2, 2}), faces({1, 5, 5})).impossible_island_share == 0.0);

  // Unweighted accuracy counts the small face as much as the large one.
  const auto small_wrong = patchseg::score_face_labels(mesh, faces({1, 2, 2}), faces({3, 2, 2}));
  CHECK_THAT(small_wrong.area_accuracy, WithinAbs(4.5 / 5.0, kTol));
  CHECK_THAT(small_wrong.face_accuracy, WithinAbs(2.0 / 3.0, kTol));
}

TEST_CASE("the dataset accuracy is the mean of per-mesh accuracies (Eq. 5)", "[eval][score]") {
  using Catch::Matchers::WithinAbs;
  // A large mesh scored perfectly and a small one at 40%: the mean is 70%
  // whatever the meshes' areas, unlike pooled area (which would give ~99%).
  const auto large = patchseg::score_face_labels(three_triangles(10.0), faces({1, 2, 2}), faces({1, 2, 2}));
  const auto small = patchseg::score_face_labels(three_triangles(), faces({1, 2, 2}), faces({1, 2, 5}));
  const auto summary = patchseg::summarize_scores({large, small});
  CHECK(summary.num_meshes == 2);
  CHECK_THAT(summary.mean_area_accuracy, WithinAbs(0.7, kTol));
  CHECK_THAT(summary.mean_face_accuracy, WithinAbs((1.0 + 2.0 / 3.0) / 2.0, kTol));
  // Confusion: sums of per-mesh area fractions; each mesh contributes 1 in total.
  double total = 0.0;
  for (const auto& row : summary.confusion.area)
    for (double v : row) total += v;
  CHECK_THAT(total, WithinAbs(2.0, kTol));
  // Label 2: intersection 0.9 + 0.3, true 0.9 + 0.9, predicted 0.9 + 0.3.
  CHECK_THAT(summary.iou[1], WithinAbs(1.2 / (1.8 + 1.2 - 1.2), kTol));
  CHECK(summary.confusion.faces[1][1] == 3);
  CHECK_THROWS_AS(patchseg::summarize_scores({}), patchseg::Error);
}

TEST_CASE("score_face_labels rejects sizes and labels it cannot score", "[eval][score]") {
  const auto mesh = three_triangles();
  CHECK_THROWS_AS(patchseg::score_face_labels(mesh, faces({1, 2}), faces({1, 2, 2})), patchseg::Error);
  CHECK_THROWS_AS(patchseg::score_face_labels(mesh, faces({1, 2, 2}), faces({1, 2, 9})), patchseg::Error);
  patchseg::TriangleMesh flat = mesh;
  flat.vertices.col(1).setZero();
  flat.vertices.col(0).setZero();
  CHECK_THROWS_AS(patchseg::score_face_labels(flat, faces({1, 2, 2}), faces({1, 2, 2})), patchseg::Error);
}

TEST_CASE("faces the truth leaves unlabelled (0) are scored nowhere", "[eval][score]") {
  using Catch::Matchers::WithinAbs;
  const auto mesh = three_triangles();
  // The largest face (area 3) is debris: whatever is predicted there, the
  // scores are those of the two labelled faces (area 0.5 + 1.5).
  for (int debris_prediction : {2, 7}) {
    const auto score = patchseg::score_face_labels(mesh, faces({1, 2, 0}), faces({1, 5, debris_prediction}));
    CHECK_THAT(score.area_accuracy, WithinAbs(0.5 / 2.0, kTol));
    CHECK_THAT(score.face_accuracy, WithinAbs(0.5, kTol));
    double total = 0.0;
    long long counted = 0;
    for (std::size_t t = 0; t < score.confusion.area.size(); ++t)
      for (std::size_t p = 0; p < score.confusion.area.size(); ++p) {
        total += score.confusion.area[t][p];
        counted += score.confusion.faces[t][p];
      }
    CHECK_THAT(total, WithinAbs(1.0, kTol));
    CHECK(counted == 2);
  }
  // A prediction may not say 0, and a mesh with nothing labelled cannot be scored.
  CHECK_THROWS_AS(patchseg::score_face_labels(mesh, faces({1, 2, 0}), faces({1, 2, 0})), patchseg::Error);
  CHECK_THROWS_AS(patchseg::score_face_labels(mesh, faces({0, 0, 0}), faces({1, 2, 2})), patchseg::Error);
  // Vertex accuracy over the labelled vertices only: vertex 4 lies on the debris face alone.
  auto truth = labelled_three_triangles();
  truth.face_labels = faces({1, 2, 0});
  truth.vertex_labels = patchseg::VertexData<int>(std::vector<int>{1, 1, 2, 2, 0});
  patchseg::MeshPrediction prediction;
  prediction.vertex_labels = patchseg::VertexData<int>(std::vector<int>{1, 1, 2, 2, 6});
  prediction.face_labels = faces({1, 2, 6});
  const auto score = patchseg::score_prediction(truth, prediction);
  CHECK_THAT(score.area_accuracy, WithinAbs(1.0, kTol));
  CHECK_THAT(*score.vertex_accuracy, WithinAbs(1.0, kTol));
}

TEST_CASE("ground truth scored as a prediction gives 100% on every fixture", "[eval][score]") {
  for (const char* name : {"meshcnn", "maron", "generic"}) {
    INFO(name);
    const auto index = patchseg::index_dataset(std::string(PATCHSEG_TEST_DATA) + "/datasets/" + name);
    std::vector<patchseg::MeshScore> scores;
    patchseg::check_dataset(index, {}, [&](const patchseg::LabeledMesh& truth) {
      patchseg::MeshPrediction by_face;
      by_face.face_labels = truth.face_labels;
      const auto s = patchseg::score_prediction(truth, by_face);
      CHECK(s.area_accuracy == 1.0);
      CHECK(s.face_accuracy == 1.0);
      CHECK(s.name == truth.entry.name);
      scores.push_back(s);
      // Vertex ground truth scores 100% per vertex; through the vote it
      // reproduces the faces up to the vertex rule's ceiling.
      patchseg::MeshPrediction by_vertex;
      by_vertex.vertex_labels = truth.vertex_labels;
      const auto v = patchseg::score_prediction(truth, by_vertex);
      REQUIRE(v.vertex_accuracy.has_value());
      CHECK(*v.vertex_accuracy == 1.0);
      CHECK(v.area_accuracy <= 1.0);
    });
    REQUIRE_FALSE(scores.empty());
    const auto summary = patchseg::summarize_scores(scores);
    CHECK(summary.mean_area_accuracy == 1.0);
    for (std::size_t c = 0; c < summary.iou.size(); ++c)
      if (!std::isnan(summary.iou[c])) CHECK(summary.iou[c] == 1.0);
  }
}

TEST_CASE("score_prediction votes vertex predictions and checks their size", "[eval][score]") {
  using Catch::Matchers::WithinAbs;
  const patchseg::LabeledMesh truth = labelled_three_triangles();
  patchseg::MeshPrediction prediction;
  // Faces (0 1 2) -> 1 1 2 -> 1; (1 3 2) -> 1 2 2 -> 2; (2 3 4) -> 2 2 5 -> 2.
  prediction.vertex_labels = patchseg::VertexData<int>(std::vector<int>{1, 1, 2, 2, 5});
  const auto score = patchseg::score_prediction(truth, prediction);
  CHECK_THAT(score.area_accuracy, WithinAbs(1.0, kTol));
  REQUIRE(score.vertex_accuracy.has_value());
  CHECK_THAT(*score.vertex_accuracy, WithinAbs(4.0 / 5.0, kTol));
  prediction.vertex_labels = patchseg::VertexData<int>(std::vector<int>{1, 1, 2, 2});
  CHECK_THROWS_AS(patchseg::score_prediction(truth, prediction), patchseg::Error);
  CHECK_THROWS_AS(patchseg::score_prediction(truth, patchseg::MeshPrediction{}), patchseg::Error);
}

TEST_CASE("score_prediction scores given face labels as they are, vertex labels beside them", "[eval][score]") {
  using Catch::Matchers::WithinAbs;
  const patchseg::LabeledMesh truth = labelled_three_triangles();
  patchseg::MeshPrediction prediction;
  // The vote of these vertex labels would give 1 2 2 (all right); the face
  // labels given get the face of area 3 wrong, and they are what is scored.
  prediction.vertex_labels = patchseg::VertexData<int>(std::vector<int>{1, 1, 2, 2, 5});
  prediction.face_labels = faces({1, 2, 5});
  const auto score = patchseg::score_prediction(truth, prediction);
  CHECK_THAT(score.area_accuracy, WithinAbs(2.0 / 5.0, kTol));
  CHECK_THAT(score.face_accuracy, WithinAbs(2.0 / 3.0, kTol));
  REQUIRE(score.vertex_accuracy.has_value());
  CHECK_THAT(*score.vertex_accuracy, WithinAbs(4.0 / 5.0, kTol));
  prediction.face_labels = faces({1, 2});
  CHECK_THROWS_AS(patchseg::score_prediction(truth, prediction), patchseg::Error);
}
