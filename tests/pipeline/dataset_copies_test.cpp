#include "pipeline/dataset_copies.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "host/core/error.hpp"
#include "host/dataset/dataset_index.hpp"
#include "host/dataset/label_file.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "host/mesh/mesh_primitives.hpp"
#include "host/mesh/mesh_writer.hpp"
#include "tests/support/temp_path.hpp"

using namespace patchseg;
namespace fs = std::filesystem;

namespace {

// 642 vertices, 1280 faces on the unit sphere, labelled in eight bands of z.
TriangleMesh ball() { return make_icosphere(1.0, 3); }

std::vector<int> band_labels(const TriangleMesh& mesh) {
  std::vector<int> labels;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double z =
        (mesh.vertex(mesh.faces(f, 0)) + mesh.vertex(mesh.faces(f, 1)) + mesh.vertex(mesh.faces(f, 2))).z() / 3;
    labels.push_back(std::clamp(static_cast<int>((z + 1.0) * 4.0) + 1, 1, 8));
  }
  return labels;
}

// A generic-layout dataset holding the ball as test/ball.obj with its face labels.
std::string ball_dataset(const std::string& folder) {
  const fs::path dir = patchseg::testing::temp_path(folder, "dataset");
  fs::remove_all(dir);
  fs::create_directories(dir / "test");
  write_mesh((dir / "test" / "ball.obj").string(), ball());
  write_label_file((dir / "test" / "ball.face.txt").string(), band_labels(ball()));
  return dir.string();
}

std::string file_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

LabeledMesh load_copy(const std::string& out, bool allow_unlabelled = true) {
  const std::vector<DatasetEntry> entries = split_entries(index_dataset(out), "test");
  REQUIRE(entries.size() == 1);
  LabelTransferOptions options;
  options.allow_unlabelled = allow_unlabelled;
  return load_labeled_mesh(entries.front(), options);
}

std::map<std::array<int, 3>, int> labels_by_corners(const TriangleMesh& mesh, const std::vector<int>& labels) {
  std::map<std::array<int, 3>, int> by_corners;
  for (int f = 0; f < mesh.num_faces(); ++f)
    by_corners[{mesh.faces(f, 0), mesh.faces(f, 1), mesh.faces(f, 2)}] = labels[f];
  return by_corners;
}

}  // namespace

TEST_CASE("perturbed copies carry each kept face's label and mark debris unlabelled", "[pipeline][copies]") {
  pipeline::DatasetCopyOptions options;
  options.dataset = ball_dataset("patchseg_dataset_copies_test");
  options.out = patchseg::testing::temp_path("patchseg_dataset_copies_test", "perturbed").string();
  fs::remove_all(options.out);
  options.levels = 0;
  options.seed = 4;
  options.perturbation.noise = 0.005;
  options.perturbation.hole_fraction = 0.2;
  options.perturbation.debris_faces = 7;
  options.perturbation.stray_vertices = 3;
  std::vector<pipeline::MeshCopy> heard;
  CHECK(pipeline::copy_dataset(options, [&](const pipeline::MeshCopy& c) { heard.push_back(c); }) == 1);
  REQUIRE(heard.size() == 1);
  CHECK(heard[0].faces == 1280 - 256 + 7);
  CHECK(heard[0].debris_faces == 7);
  CHECK(heard[0].vertices == 642 + 21 + 3);

  const LabeledMesh copy = load_copy(options.out);
  const TriangleMesh& mesh = copy.mesh.input;
  REQUIRE(mesh.num_faces() == 1280 - 256 + 7);
  REQUIRE(copy.face_labels.size() == static_cast<std::size_t>(mesh.num_faces()));
  // Kept faces: the same corners as in the clean mesh, with its label.
  const auto clean = labels_by_corners(ball(), band_labels(ball()));
  for (int f = 0; f < mesh.num_faces() - 7; ++f) {
    const auto it = clean.find({mesh.faces(f, 0), mesh.faces(f, 1), mesh.faces(f, 2)});
    REQUIRE(it != clean.end());
    CHECK(copy.face_labels[f] == it->second);
  }
  for (int f = mesh.num_faces() - 7; f < mesh.num_faces(); ++f) {
    CHECK(copy.face_labels[f] == kUnlabelled);
    for (int k = 0; k < 3; ++k) CHECK(copy.vertex_labels[mesh.faces(f, k)] == kUnlabelled);
  }
  // The noise: sigma 0.005 of the diagonal along the (radial) normal.
  double sum = 0.0;
  for (int v = 0; v < 642; ++v) sum += std::pow(mesh.vertex(v).norm() - 1.0, 2);
  CHECK(std::sqrt(sum / 642) == Approx(0.005 * 2.0 * std::sqrt(3.0)).epsilon(0.1));
  // Without allow_unlabelled, a 0 in the ground truth is an error, as in any dataset.
  CHECK_THROWS_AS(load_copy(options.out, false), InputError);

  SECTION("the same seed writes the same files, another seed others") {
    pipeline::DatasetCopyOptions again = options;
    again.out = patchseg::testing::temp_path("patchseg_dataset_copies_test", "again").string();
    pipeline::copy_dataset(again);
    const fs::path a = fs::path(options.out) / "test", b = fs::path(again.out) / "test";
    CHECK(file_text(a / "ball.obj") == file_text(b / "ball.obj"));
    CHECK(file_text(a / "ball.face.txt") == file_text(b / "ball.face.txt"));
    again.seed = 5;
    pipeline::copy_dataset(again);
    CHECK(file_text(a / "ball.obj") != file_text(b / "ball.obj"));
  }
}

TEST_CASE("labels_from carries a clean segmentation's labels instead of the ground truth", "[pipeline][copies]") {
  pipeline::DatasetCopyOptions options;
  options.dataset = ball_dataset("patchseg_dataset_copies_from_test");
  const fs::path predictions = patchseg::testing::temp_path("patchseg_dataset_copies_from_test", "predictions");
  fs::create_directories(predictions);
  std::vector<int> predicted(1280);
  for (int f = 0; f < 1280; ++f) predicted[f] = 1 + f % 8;
  write_label_file((predictions / "ball.face.txt").string(), predicted);
  options.labels_from = predictions.string();
  options.out = patchseg::testing::temp_path("patchseg_dataset_copies_from_test", "copy").string();
  fs::remove_all(options.out);
  options.levels = 0;
  options.perturbation.hole_fraction = 0.05;
  pipeline::copy_dataset(options);
  const LabeledMesh copy = load_copy(options.out);
  const auto expected = labels_by_corners(ball(), predicted);
  REQUIRE(copy.mesh.input.num_faces() == 1280 - 64);
  for (int f = 0; f < copy.mesh.input.num_faces(); ++f) {
    const TriangleMesh& m = copy.mesh.input;
    CHECK(copy.face_labels[f] == expected.at({m.faces(f, 0), m.faces(f, 1), m.faces(f, 2)}));
  }
  // Unperturbed, the copy is the clean mesh with the segmentation's labels.
  options.perturbation = {};
  fs::remove_all(options.out);
  pipeline::copy_dataset(options);
  CHECK(load_copy(options.out).face_labels.values() == predicted);

  // A file of the wrong length or a missing one is refused before anything is written.
  predicted.pop_back();
  write_label_file((predictions / "ball.face.txt").string(), predicted);
  fs::remove_all(options.out);
  CHECK_THROWS_AS(pipeline::copy_dataset(options), InputError);
  fs::remove(predictions / "ball.face.txt");
  CHECK_THROWS_AS(pipeline::copy_dataset(options), InputError);
  CHECK_FALSE(fs::exists(options.out));
  // Nothing to change is an error too.
  options.labels_from.clear();
  CHECK_THROWS_AS(pipeline::copy_dataset(options), Error);
}
