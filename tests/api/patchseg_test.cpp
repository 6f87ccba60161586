// The public API (include/patchseg/patchseg.hpp): meshes in from files and
// arrays, the defaults of `patchseg segment`, the labels of the pipeline's
// Segmenter on the bundled model, the files segment writes, and each failure
// as api::Error of its exit code's category, naming what failed.

#include "patchseg/patchseg.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/mesh/mannequin.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "host/mesh/mesh_writer.hpp"
#include "pipeline/segmentation_files.hpp"
#include "pipeline/segmenter.hpp"
#include "tests/support/cl_test_device.hpp"
#include "tests/support/temp_path.hpp"

namespace api = patchseg::api;

namespace {

const std::vector<double> kTetrahedronVertices = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
const std::vector<int> kTetrahedronFaces = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

// Runs work() and returns the api::Error it throws (fails when it throws none).
template <typename Work>
api::Error api_error_of(Work&& work) {
  try {
    work();
  } catch (const api::Error& e) {
    return e;
  }
  FAIL("no api::Error thrown");
  return api::Error(api::ErrorKind::kInternal, "");
}

// A coarse mannequin written as an OBJ file, once per process.
const std::string& api_test_figure() {
  static const std::string path = [] {
    patchseg::MannequinOptions options;
    options.cell_size = 0.12;
    const std::string file = patchseg::testing::temp_path("patchseg_api_test", "figure.obj").string();
    patchseg::write_mesh(file, patchseg::make_mannequin(options).mesh);
    return file;
  }();
  return path;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("body parts are named, 0 is unlabelled", "[api]") {
  CHECK(api::body_part_name(0) == "unlabelled");
  CHECK(api::body_part_name(1) == "head");
  CHECK(api::body_part_name(api::kNumBodyParts) == "foot");
  const api::Error e = api_error_of([] { api::body_part_name(9); });
  CHECK(e.kind() == api::ErrorKind::kUsage);
  CHECK(e.exit_code() == 2);
  CHECK_THAT(e.what(), Catch::Contains("9"));
}

TEST_CASE("a mesh from arrays keeps its vertices and triangles", "[api]") {
  const api::Mesh mesh = api::Mesh::from_arrays(kTetrahedronVertices, kTetrahedronFaces, "tetrahedron");
  CHECK(mesh.name() == "tetrahedron");
  CHECK(mesh.num_vertices() == 4);
  CHECK(mesh.num_faces() == 4);
  CHECK(mesh.vertices() == kTetrahedronVertices);
  CHECK(mesh.faces() == kTetrahedronFaces);
  CHECK(mesh.issues().empty());
}

TEST_CASE("a mesh that cannot be read or validated is an input error naming it", "[api]") {
  api::Error e = api_error_of([] { api::Mesh::from_arrays({0, 0, 0, 1}, {0, 1, 2}, "ragged"); });
  CHECK(e.kind() == api::ErrorKind::kInput);
  CHECK_THAT(e.what(), Catch::StartsWith("ragged: ") && Catch::Contains("rows of 3"));
  e = api_error_of([] { api::Mesh::from_arrays(kTetrahedronVertices, {0, 1, 7}, "past_the_end"); });
  CHECK(e.kind() == api::ErrorKind::kInput);
  CHECK_THAT(e.what(), Catch::StartsWith("past_the_end: "));
  const std::string missing = patchseg::testing::temp_path("patchseg_api_test", "no_such.obj").string();
  e = api_error_of([&] { api::Mesh::read(missing); });
  CHECK(e.kind() == api::ErrorKind::kInput);
  CHECK(e.exit_code() == 3);
  CHECK_THAT(e.what(), Catch::StartsWith(missing));
}

TEST_CASE("the options default to those of patchseg segment", "[api]") {
  const api::SegmentOptions options;
  const patchseg::pipeline::SegmentOptions pipeline;
  CHECK(options.max_vertices == pipeline.max_vertices);
  CHECK(options.smoothing_iterations == pipeline.smoothing_iterations);
  CHECK(options.prior_exponent == pipeline.prior_exponent);
  CHECK(options.mirror_average == (pipeline.mirror == patchseg::nn::TestTimeMirror::kAverage));
  CHECK(options.face_vote == api::FaceVote::kProbability);
  CHECK(pipeline.face_vote == patchseg::FaceVote::kProbability);
  CHECK(options.face_smoothing_iterations == pipeline.face_smoothing_iterations);
  CHECK(options.min_component_share == pipeline.body.min_component_share);
  CHECK(options.label_left_out == pipeline.label_left_out);
  CHECK(options.max_grid_memory_mib << 20 == pipeline.max_grid_bytes);
}

TEST_CASE("a missing model is an input error, an unknown device a device error", "[api]") {
  const std::string missing = patchseg::testing::temp_path("patchseg_api_test", "no_such.psm").string();
  api::Error e = api_error_of([&] { api::Segmenter({{missing}, ""}); });
  CHECK(e.kind() == api::ErrorKind::kInput);
  CHECK_THAT(e.what(), Catch::StartsWith(missing));
  e = api_error_of([] { api::Segmenter({{}, "no such device"}); });
  CHECK(e.kind() == api::ErrorKind::kDevice);
  CHECK(e.exit_code() == 4);
  CHECK_THAT(e.what(), Catch::Contains("no such device"));
}

TEST_CASE("the API's labels are the pipeline's, and its files those segment writes", "[api]") {
  api::Segmenter segmenter;
  REQUIRE(segmenter.models().size() == 1);
  const std::string model = segmenter.models().front();
  CHECK_THAT(model, Catch::EndsWith("share/patchseg/models/default.psm"));
  const int classes = segmenter.classes();
  CHECK(classes == api::kNumBodyParts);

  const api::Mesh mesh = api::Mesh::read(api_test_figure());
  api::SegmentOptions options;
  options.max_vertices = 300;  // a simplification, and its labels carried back
  int progress_calls = 0;
  options.on_progress = [&](int done, int total) {
    ++progress_calls;
    CHECK(done <= total);
  };
  const api::Segmentation s = segmenter.segment(mesh, options);
  CHECK(progress_calls >= 1);
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  REQUIRE(s.classes == classes);
  REQUIRE(s.vertex_labels.size() == nv);
  REQUIRE(s.vertex_confidence.size() == nv);
  REQUIRE(s.vertex_probabilities.size() == nv * classes);
  REQUIRE(s.face_labels.size() == nf);
  REQUIRE(s.face_probabilities.size() == nf * classes);
  CHECK(s.classified_vertices <= 300);

  const patchseg::ValidatedMesh validated = patchseg::load_mesh(api_test_figure());
  patchseg::pipeline::Segmenter pipeline(patchseg::testing::cl_test_device(), {model});
  patchseg::pipeline::SegmentOptions pipeline_options;
  pipeline_options.max_vertices = 300;
  const patchseg::pipeline::Segmentation expected = pipeline.segment(validated, pipeline_options);
  CHECK(s.vertex_labels == expected.vertex_labels.values());
  CHECK(s.face_labels == expected.face_labels.values());
  CHECK(s.vertex_confidence == expected.vertex_confidence.values());
  CHECK(s.vertex_probabilities == expected.probabilities.values());
  const std::string warning = patchseg::pipeline::body_warning(expected.body, pipeline_options.label_left_out);
  CHECK(s.warnings == (warning.empty() ? std::vector<std::string>{} : std::vector{warning}));
  // Each face's row is the mean of its corners'.
  const std::vector<int> faces = mesh.faces();
  for (std::size_t f = 0; f < nf; f += 97) {
    for (int c = 0; c < classes; ++c) {
      double mean = 0;
      for (int k = 0; k < 3; ++k) mean += s.vertex_probabilities[faces[3 * f + k] * classes + c] / 3.0;
      CHECK(s.face_probabilities[f * classes + c] == Approx(mean).margin(1e-6));
    }
  }

  const std::string out = patchseg::testing::temp_path("patchseg_api_test", "api.ply").string();
  const std::string reference = patchseg::testing::temp_path("patchseg_api_test", "pipeline.ply").string();
  api::write_outputs(out, mesh, s, {false, 64});
  patchseg::pipeline::write_segmentation_files(reference, validated, expected, {false, 64});
  for (const char* ext : {".vertex.txt", ".face.txt", ".confidence.txt"}) {
    CHECK(file_text(patchseg::pipeline::companion_path(out, ext)) ==
          file_text(patchseg::pipeline::companion_path(reference, ext)));
  }
  CHECK_FALSE(std::filesystem::exists(patchseg::pipeline::companion_path(out, ".png")));

  // A segmentation of another mesh, or an output that is no .ply, is refused.
  const api::Mesh other = api::Mesh::from_arrays(kTetrahedronVertices, kTetrahedronFaces);
  api::Error e = api_error_of([&] { api::write_outputs(out, other, s); });
  CHECK(e.kind() == api::ErrorKind::kUsage);
  e = api_error_of([&] { api::write_outputs(out + ".obj", mesh, s); });
  CHECK(e.kind() == api::ErrorKind::kInput);
  CHECK_THAT(e.what(), Catch::StartsWith(out + ".obj"));
  // Options out of range are usage errors, before any work.
  options.max_vertices = 2;
  e = api_error_of([&] { segmenter.segment(mesh, options); });
  CHECK(e.kind() == api::ErrorKind::kUsage);
  CHECK_THAT(e.what(), Catch::Contains("max_vertices"));
}
