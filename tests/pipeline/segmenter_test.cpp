// Segmentation of a mesh by checkpoints: the labels are the argmax of the
// probabilities, chunking and an ensemble of a model with itself change
// nothing, a simplified mesh carries its labels back, and models that cannot
// be averaged are refused.

#include "pipeline/segmenter.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "host/core/error.hpp"
#include "host/mesh/mannequin.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "nn/checkpoint.hpp"
#include "pipeline/model_inputs.hpp"
#include "pipeline/preprocess_cache.hpp"
#include "tests/nn/nn_test_support.hpp"
#include "tests/nn/training_test_support.hpp"
#include "tests/support/temp_path.hpp"

using namespace patchseg;
using namespace patchseg::pipeline;
using patchseg::nn::testing::device;

namespace {

// An untrained width-1/8 VGG16 on the default inputs (WCA, 32 x 32), saved
// with its inputs record as `patchseg train` saves a model.
std::string untrained_model(const std::string& name, int classes = 8, std::uint64_t seed = 5) {
  const MeshInputOptions inputs;
  const std::vector<std::string> channels = descriptor_channel_names(FeatureSet::parse(inputs.descriptors.feature_set));
  nn::Vgg16Options options = nn::testing::tiny_vgg16(static_cast<int>(channels.size()), true, seed);
  options.classes = classes;
  nn::Vgg16 model(device(), options);
  nn::TrainingState state;
  state.inputs = describe_model_inputs(preprocess_fingerprint(inputs), channels);
  const std::string path = patchseg::testing::temp_path("patchseg_segmenter_test", name).string();
  nn::save_checkpoint(path, model, nullptr, state);
  return path;
}

const TriangleMesh& coarse_figure() {
  static const TriangleMesh mesh = [] {
    MannequinOptions m;
    m.cell_size = 0.12;
    return make_mannequin(m).mesh;
  }();
  return mesh;
}

void check_close(const VertexProbabilities& got, const VertexProbabilities& want) {
  REQUIRE(got.rows() == want.rows());
  REQUIRE(got.classes() == want.classes());
  for (std::size_t i = 0; i < got.values().size(); ++i) {
    INFO("entry " << i);
    CHECK(got.values()[i] == Approx(want.values()[i]).margin(1e-6));
  }
}

}  // namespace

TEST_CASE("segmenter: labels and confidences follow the vertex probabilities", "[pipeline][segmenter]") {
  const TriangleMesh& mesh = coarse_figure();
  Segmenter segmenter(device(), {untrained_model("a.psm")});
  SegmentOptions options;
  options.max_vertices = 0;
  const Segmentation s = segmenter.segment(mesh, mesh.faces, options);
  const auto n = static_cast<std::size_t>(mesh.num_vertices());
  REQUIRE(s.probabilities.rows() == n);
  REQUIRE(s.probabilities.classes() == 8);
  REQUIRE(s.vertex_labels.size() == n);
  REQUIRE(s.face_labels.size() == static_cast<std::size_t>(mesh.num_faces()));
  CHECK(s.classified_vertices == mesh.num_vertices());
  CHECK(s.chunks == 1);
  for (std::size_t v = 0; v < n; ++v) {
    INFO("vertex " << v);
    double sum = 0.0;
    for (int c = 0; c < 8; ++c) sum += s.probabilities(v, c);
    CHECK(sum == Approx(1.0).margin(1e-5));
    CHECK(s.vertex_labels[v] == s.probabilities.argmax(v) + 1);
    CHECK(s.vertex_confidence[v] == s.probabilities(v, s.vertex_labels[v] - 1));
  }
  for (const int label : s.face_labels) CHECK((label >= 1 && label <= 8));

  SECTION("chunks of a few vertices give the same probabilities") {
    SegmentOptions chunked = options;
    chunked.max_grid_bytes = 7 * 32 * 32 * 3 * 8;  // seven vertices' grid maps
    const Segmentation c = segmenter.segment(mesh, mesh.faces, chunked);
    CHECK(c.chunks == (mesh.num_vertices() + 6) / 7);
    check_close(c.probabilities, s.probabilities);
  }
  SECTION("a model averaged with itself is the model") {
    const std::string path = untrained_model("a.psm");
    Segmenter twice(device(), {path, path});
    check_close(twice.segment(mesh, mesh.faces, options).probabilities, s.probabilities);
  }
  SECTION("a simplified mesh gives every vertex the probabilities of a classified one") {
    SegmentOptions simplified = options;
    simplified.max_vertices = mesh.num_vertices() / 2;
    const Segmentation c = segmenter.segment(mesh, mesh.faces, simplified);
    CHECK(c.classified_vertices <= simplified.max_vertices);
    REQUIRE(c.probabilities.rows() == n);
    for (std::size_t v = 0; v < n; ++v) CHECK(c.vertex_labels[v] == c.probabilities.argmax(v) + 1);
  }
  SECTION("several budgets average the probabilities of each one alone") {
    SegmentOptions coarse = options;
    coarse.max_vertices = mesh.num_vertices() / 2;
    const Segmentation half = segmenter.segment(mesh, mesh.faces, coarse);
    SegmentOptions both = coarse;
    both.more_max_vertices = {0, mesh.num_vertices() + 10, coarse.max_vertices};  // the mesh itself, twice; repeated
    const Segmentation mean = segmenter.segment(mesh, mesh.faces, both);
    CHECK(mean.classified_vertices == mesh.num_vertices());
    REQUIRE(mean.probabilities.rows() == n);
    for (std::size_t v = 0; v < n; ++v) {
      for (int c = 0; c < mean.probabilities.classes(); ++c) {
        CHECK(mean.probabilities(v, c) ==
              Approx(0.5 * (half.probabilities(v, c) + s.probabilities(v, c))).margin(1e-6));
      }
    }
  }
  SECTION("the part graph at weight 0 keeps the most probable face labels; it needs the probability vote") {
    SegmentOptions on_graph = options;
    on_graph.part_boundaries.emplace(8);
    on_graph.part_graph.boundary_weight = 0.0;
    CHECK(segmenter.segment(mesh, mesh.faces, on_graph).face_labels == s.face_labels);
    on_graph.part_graph.boundary_weight = 1e3;  // boundaries outweigh every face: one label left
    const FaceData<int> one = segmenter.segment(mesh, mesh.faces, on_graph).face_labels;
    CHECK(std::all_of(one.begin(), one.end(), [&](int label) { return label == one[0]; }));
    on_graph.face_vote = FaceVote::kMajority;
    CHECK_THROWS_AS(segmenter.segment(mesh, mesh.faces, on_graph), UsageError);
  }
}

TEST_CASE("segmenter: models of other class counts or without inputs are refused", "[pipeline][segmenter]") {
  const std::string eight = untrained_model("eight.psm");
  const std::string six = untrained_model("six.psm", 6);
  CHECK_THROWS_AS(Segmenter(device(), {eight, six}), InputError);
  CHECK_THROWS_AS(Segmenter(device(), {}), Error);
  nn::Vgg16 bare(device(), nn::testing::tiny_vgg16(31));
  const std::string no_inputs = patchseg::testing::temp_path("patchseg_segmenter_test", "bare.psm").string();
  nn::save_checkpoint(no_inputs, bare, nullptr, nn::TrainingState{});
  try {
    Segmenter refused(device(), {no_inputs});
    FAIL("a model without an inputs record was accepted");
  } catch (const InputError& e) {
    CHECK(e.path() == no_inputs);
  }
}

TEST_CASE("segmenter: a file's mesh is labelled the same at every unit of length and beside debris",
          "[pipeline][segmenter]") {
  MannequinOptions m;
  m.cell_size = 0.1;  // one closed component
  const TriangleMesh figure = make_mannequin(m).mesh;
  const auto soup_at = [&](double scale) {
    PolygonSoup soup;
    for (int v = 0; v < figure.num_vertices(); ++v) soup.points.push_back(scale * figure.vertex(v));
    for (int f = 0; f < figure.num_faces(); ++f)
      soup.polygons.push_back({figure.faces(f, 0), figure.faces(f, 1), figure.faces(f, 2)});
    return soup;
  };
  Segmenter segmenter(device(), {untrained_model("a.psm")});
  const Segmentation unit = segmenter.segment(validate_mesh(soup_at(1), "unit.obj"));
  CHECK(unit.body.complete());
  for (const double scale : {1e-6, 1e6, 1e30}) {
    INFO("scale " << scale);
    const Segmentation s = segmenter.segment(validate_mesh(soup_at(scale), "scaled.obj"));
    // The unit frames differ in the last bits, which can move a discrete
    // choice (a vertex at the patch radius) and so a probability by 1e-4;
    // an untrained model's near-even probabilities then rarely flip a label.
    REQUIRE(s.probabilities.rows() == unit.probabilities.rows());
    double largest = 0;
    for (std::size_t i = 0; i < s.probabilities.values().size(); ++i)
      largest = std::max(largest, std::abs(double(s.probabilities.values()[i]) - unit.probabilities.values()[i]));
    CHECK(largest < 2e-3);
    int same = 0;
    for (std::size_t f = 0; f < s.face_labels.size(); ++f) same += s.face_labels[f] == unit.face_labels[f];
    CHECK(same >= 0.99 * static_cast<double>(s.face_labels.size()));
  }
  // Debris triangles and vertices in no face around the figure: the body's
  // labels do not change, and every element gets one.
  PolygonSoup soup = soup_at(1);
  for (int i = 0; i < 30; ++i) {
    const auto first = static_cast<int>(soup.points.size());
    const Eigen::Vector3d corner(0.1 * i - 1, 2.2, 0.05 * i);
    soup.points.insert(soup.points.end(),
                       {corner, corner + Eigen::Vector3d(0.01, 0, 0), corner + Eigen::Vector3d(0, 0.01, 0)});
    soup.polygons.push_back({first, first + 1, first + 2});
  }
  for (int i = 0; i < 100; ++i) soup.points.emplace_back(0.02 * i - 1, -0.5, 0.3);
  const ValidatedMesh scan = validate_mesh(soup, "scan.obj");
  const Segmentation s = segmenter.segment(scan);
  CHECK(s.body.debris_components == 30);
  CHECK(s.body.stray_vertices == 100);
  REQUIRE(s.face_labels.size() == static_cast<std::size_t>(scan.input.num_faces()));
  REQUIRE(s.vertex_labels.size() == static_cast<std::size_t>(scan.input.num_vertices()));
  for (int f = 0; f < figure.num_faces(); ++f) REQUIRE(s.face_labels[f] == unit.face_labels[f]);
  for (int v = 0; v < figure.num_vertices(); ++v) REQUIRE(s.vertex_labels[v] == unit.vertex_labels[v]);
  for (const int label : s.face_labels) CHECK((label >= 1 && label <= 8));
  for (const int label : s.vertex_labels) CHECK((label >= 1 && label <= 8));
  SegmentOptions unlabelled;
  unlabelled.label_left_out = false;
  const Segmentation u = segmenter.segment(scan, unlabelled);
  for (std::size_t f = figure.num_faces(); f < u.face_labels.size(); ++f) CHECK(u.face_labels[f] == 0);
  for (std::size_t v = figure.num_vertices(); v < u.vertex_labels.size(); ++v) {
    CHECK(u.vertex_labels[v] == 0);
    CHECK(u.vertex_confidence[v] == 0);
  }
}
