#include "host/eval/prediction_file.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "host/core/error.hpp"
#include "host/mesh/mesh_validation.hpp"

namespace {

namespace fs = std::filesystem;

// A fresh folder of prediction files, removed at scope exit; one name per test
// case, so test cases run in parallel by ctest do not share it.
struct PredictionDir {
  fs::path path;
  explicit PredictionDir(const std::string& name)
      : path(fs::temp_directory_path() / ("patchseg_prediction_file_test_" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~PredictionDir() { fs::remove_all(path); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path / name) << text; }
};

std::string lines(const std::vector<int>& labels) {
  std::string text;
  for (int l : labels) text += std::to_string(l) + "\n";
  return text;
}

patchseg::PredictionFile file_at(const fs::path& path, patchseg::LabelKind kind = patchseg::LabelKind::kAuto) {
  patchseg::PredictionFile file;
  file.path = path.string();
  file.kind = kind;
  return file;
}

patchseg::LabeledMesh load(const std::string& dataset, const std::string& name) {
  const auto index = patchseg::index_dataset(std::string(PATCHSEG_TEST_DATA) + "/datasets/" + dataset);
  for (const auto& entry : index.entries)
    if (entry.name == name) return patchseg::load_labeled_mesh(entry);
  FAIL("no entry " << name);
  return {};
}

}  // namespace

TEST_CASE("prediction files are found by entry name and suffix", "[eval][prediction]") {
  PredictionDir dir("find");
  CHECK_FALSE(patchseg::find_prediction_file(dir.path.string(), "shrec__16").has_value());
  dir.write("shrec__16.txt", lines({6, 6, 6, 6, 6, 7}));
  auto found = patchseg::find_prediction_file(dir.path.string(), "shrec__16");
  REQUIRE(found.has_value());
  CHECK(found->kind == patchseg::LabelKind::kAuto);
  dir.write("shrec__16.face.txt", lines({6, 6, 6, 6, 7, 7, 7, 7}));
  CHECK(patchseg::find_prediction_file(dir.path.string(), "shrec__16")->kind == patchseg::LabelKind::kFace);
  dir.write("shrec__16.vertex.txt", lines({6, 6, 6, 6, 6, 7}));
  dir.write("shrec__16.confidence.txt", "0.9\n0.8\n0.7\n0.6\n0.5\n0.4\n");
  found = patchseg::find_prediction_file(dir.path.string(), "shrec__16");
  CHECK(found->kind == patchseg::LabelKind::kVertex);
  CHECK_FALSE(found->confidence_path.empty());
}

TEST_CASE("prediction files are read per vertex or per face", "[eval][prediction]") {
  using Catch::Matchers::Contains;
  PredictionDir dir("read");
  const auto truth = load("maron", "shrec__16");  // octahedron: 6 vertices, 8 faces
  dir.write("vertex.txt", lines({6, 6, 6, 6, 6, 7}));
  const auto by_vertex = patchseg::read_prediction_file(file_at(dir.path / "vertex.txt"), truth);
  CHECK(by_vertex.vertex_labels.values() == std::vector<int>{6, 6, 6, 6, 6, 7});
  CHECK(by_vertex.face_labels.empty());
  dir.write("face.txt", lines({6, 6, 6, 6, 7, 7, 7, 7}));
  const auto by_face = patchseg::read_prediction_file(file_at(dir.path / "face.txt"), truth);
  CHECK(by_face.face_labels == truth.face_labels);
  CHECK(patchseg::score_prediction(truth, by_face).area_accuracy == 1.0);

  dir.write("wrong.txt", lines({1, 2, 3}));
  try {
    patchseg::read_prediction_file(file_at(dir.path / "wrong.txt"), truth);
    FAIL("a wrong label count was accepted");
  } catch (const patchseg::InputError& e) {
    CHECK_THAT(e.what(), Contains("wrong.txt") && Contains("3 predicted labels") && Contains("6 vertices and 8 faces"));
  }
  // A per-vertex name with a per-face count is an error, not a reinterpretation.
  CHECK_THROWS_AS(patchseg::read_prediction_file(file_at(dir.path / "face.txt", patchseg::LabelKind::kVertex), truth),
                  patchseg::InputError);
  dir.write("zero.txt", lines({6, 0, 6, 6, 6, 7}));
  CHECK_THROWS_AS(patchseg::read_prediction_file(file_at(dir.path / "zero.txt"), truth), patchseg::InputError);
}

TEST_CASE("equal vertex and face counts need an explicit kind", "[eval][prediction]") {
  using Catch::Matchers::Contains;
  PredictionDir dir("ambiguous");
  const auto truth = load("maron", "shrec__12_fix_orientation");  // tetrahedron: 4 and 4
  dir.write("tet.txt", lines({1, 2, 3, 4}));
  try {
    patchseg::read_prediction_file(file_at(dir.path / "tet.txt"), truth);
    FAIL("an ambiguous prediction file was accepted");
  } catch (const patchseg::InputError& e) {
    CHECK_THAT(e.what(), Contains("match both"));
  }
  const auto faces = patchseg::read_prediction_file(file_at(dir.path / "tet.txt"), truth, patchseg::LabelKind::kFace);
  CHECK(patchseg::score_prediction(truth, faces).area_accuracy == 1.0);
}

TEST_CASE("confidence files go with vertex predictions", "[eval][prediction]") {
  PredictionDir dir("confidence");
  const auto truth = load("maron", "shrec__16");
  dir.write("p.vertex.txt", lines({6, 6, 6, 6, 6, 7}));
  dir.write("p.confidence.txt", "0.9\n0.8\n0.7\n0.6\n0.5\n0.4\n");
  const auto file = patchseg::find_prediction_file(dir.path.string(), "p");
  REQUIRE(file.has_value());
  const auto prediction = patchseg::read_prediction_file(*file, truth);
  REQUIRE(prediction.vertex_confidence.size() == 6);
  CHECK(prediction.vertex_confidence[0] == 0.9);
  dir.write("p.confidence.txt", "0.9\nhigh\n");
  CHECK_THROWS_AS(patchseg::read_prediction_file(*file, truth), patchseg::InputError);
}

TEST_CASE("a face file beside a vertex file gives the face labels", "[eval][prediction]") {
  PredictionDir dir("both");
  const auto truth = load("maron", "shrec__16");
  dir.write("p.vertex.txt", lines({6, 6, 6, 6, 6, 7}));
  const auto vertices_only =
      patchseg::read_prediction_file(*patchseg::find_prediction_file(dir.path.string(), "p"), truth);
  CHECK(vertices_only.face_labels.empty());
  dir.write("p.face.txt", lines({7, 7, 7, 7, 7, 7, 7, 7}));
  const auto file = patchseg::find_prediction_file(dir.path.string(), "p");
  REQUIRE(file.has_value());
  CHECK(file->kind == patchseg::LabelKind::kVertex);
  const auto both = patchseg::read_prediction_file(*file, truth);
  CHECK(both.vertex_labels.values() == std::vector<int>{6, 6, 6, 6, 6, 7});
  CHECK(both.face_labels.values() == std::vector<int>(static_cast<std::size_t>(truth.mesh.input.num_faces()), 7));
  // Asking for vertex predictions scores the vertices' vote alone.
  CHECK(patchseg::read_prediction_file(*file, truth, patchseg::LabelKind::kVertex).face_labels.empty());
  dir.write("p.face.txt", lines({7, 7}));
  CHECK_THROWS_AS(patchseg::read_prediction_file(*file, truth), patchseg::InputError);
}

TEST_CASE("a kind asked for chooses the file of that kind", "[eval][prediction]") {
  PredictionDir dir("kind");
  const auto truth = load("maron", "shrec__16");
  const std::vector<int> vertex_labels{6, 6, 6, 6, 6, 7};
  const std::vector<int> face_labels(static_cast<std::size_t>(truth.mesh.input.num_faces()), 7);
  dir.write("p.vertex.txt", lines(vertex_labels));
  dir.write("p.face.txt", lines(face_labels));
  const auto faces = patchseg::find_prediction_file(dir.path.string(), "p", patchseg::LabelKind::kFace);
  REQUIRE(faces.has_value());
  CHECK(faces->path == (dir.path / "p.face.txt").string());
  const auto face_prediction = patchseg::read_prediction_file(*faces, truth, patchseg::LabelKind::kFace);
  CHECK(face_prediction.face_labels.values() == face_labels);
  CHECK(face_prediction.vertex_labels.empty());
  const auto vertices = patchseg::find_prediction_file(dir.path.string(), "p", patchseg::LabelKind::kVertex);
  REQUIRE(vertices.has_value());
  CHECK(vertices->path == (dir.path / "p.vertex.txt").string());
  // Without a file of the kind, <name>.txt is read; a file of the other kind is not.
  fs::remove(dir.path / "p.face.txt");
  CHECK_FALSE(patchseg::find_prediction_file(dir.path.string(), "p", patchseg::LabelKind::kFace).has_value());
  dir.write("p.txt", lines(face_labels));
  CHECK(patchseg::find_prediction_file(dir.path.string(), "p", patchseg::LabelKind::kFace)->path ==
        (dir.path / "p.txt").string());
}

TEST_CASE("face files of a polygon mesh: one label per polygon or per triangle", "[eval][prediction]") {
  using Catch::Matchers::Contains;
  PredictionDir dir("polygons");
  patchseg::LabeledMesh truth;
  truth.entry.name = "cube";
  truth.entry.mesh_path = std::string(PATCHSEG_TEST_DATA) + "/mesh/cube_quads.obj";
  truth.mesh = patchseg::load_mesh(truth.entry.mesh_path);  // 6 quads, 12 triangles
  truth.num_file_faces = 6;
  dir.write("quads.face.txt", lines({1, 2, 3, 4, 5, 6}));
  const auto per_quad =
      patchseg::read_prediction_file(file_at(dir.path / "quads.face.txt", patchseg::LabelKind::kFace), truth);
  REQUIRE(per_quad.face_labels.size() == 12);
  for (int t = 0; t < 12; ++t) CHECK(per_quad.face_labels[t] == truth.mesh.input_face_polygon[t] + 1);
  // What segment writes: one label per triangle of its triangulated output.
  std::vector<int> per_triangle(12);
  for (int t = 0; t < 12; ++t) per_triangle[t] = 1 + t % 8;
  dir.write("triangles.face.txt", lines(per_triangle));
  CHECK(patchseg::read_prediction_file(file_at(dir.path / "triangles.face.txt", patchseg::LabelKind::kFace), truth)
            .face_labels.values() == per_triangle);
  dir.write("seven.face.txt", lines({1, 1, 1, 1, 1, 1, 1}));
  try {
    patchseg::read_prediction_file(file_at(dir.path / "seven.face.txt", patchseg::LabelKind::kFace), truth);
    FAIL("7 labels were accepted for 6 quads");
  } catch (const patchseg::InputError& e) {
    CHECK_THAT(e.what(), Contains("seven.face.txt") && Contains("7 predicted labels") && Contains("12 triangles"));
  }
}
