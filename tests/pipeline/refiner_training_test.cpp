#include "pipeline/refiner_training.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <numeric>

#include "host/core/error.hpp"
#include "host/dataset/label_file.hpp"
#include "host/descriptors/npy_writer.hpp"
#include "host/mesh/mannequin.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "host/mesh/mesh_writer.hpp"
#include "pipeline/body_mesh.hpp"
#include "pipeline/refiner.hpp"

namespace patchseg::pipeline {
namespace {

namespace fs = std::filesystem;

// Probabilities of a patch network that is right with 0.7 everywhere except
// on the head, which it takes for an upper arm (0.6 against 0.3): the kind of
// island of impossible labels the global refinement is there to correct.
std::vector<float> islanded_probabilities(const VertexData<int>& labels) {
  constexpr int kClasses = 8;
  std::vector<float> p(labels.size() * kClasses);
  for (std::size_t v = 0; v < labels.size(); ++v) {
    float* row = p.data() + v * kClasses;
    if (labels[v] == 1) {
      std::fill(row, row + kClasses, 0.1f / 6);
      row[0] = 0.3f;
      row[3] = 0.6f;
    } else {
      std::fill(row, row + kClasses, 0.3f / 7);
      row[labels[v] - 1] = 0.7f;
    }
  }
  return p;
}

// DIR/data/train/poseN.{obj,txt} for seeds 1..count, and DIR/predictions/poseN.probabilities.npy.
void write_refiner_dataset(const fs::path& dir, int count) {
  fs::remove_all(dir);
  fs::create_directories(dir / "data" / "train");
  fs::create_directories(dir / "predictions");
  for (int seed = 1; seed <= count; ++seed) {
    MannequinOptions options;
    options.seed = static_cast<unsigned>(seed);
    options.cell_size = 0.12;
    const Mannequin m = make_mannequin(options);
    const std::string name = "pose" + std::to_string(seed);
    write_mesh((dir / "data" / "train" / (name + ".obj")).string(), m.mesh);
    write_label_file((dir / "data" / "train" / (name + ".txt")).string(), m.vertex_labels.values());
    const std::vector<float> p = islanded_probabilities(m.vertex_labels);
    write_npy_float32(probabilities_path((dir / "predictions").string(), name), p.data(), m.vertex_labels.size(), 8);
  }
}

RefinerTrainingOptions small_refiner_options(const fs::path& dir) {
  RefinerTrainingOptions o;
  o.dataset = (dir / "data").string();
  o.predictions = (dir / "predictions").string();
  o.out = (dir / "refiner.psr").string();
  o.epochs = 15;
  o.validation_fraction = 0;
  o.inputs.eigenpairs = 32;
  o.width = 16;
  o.blocks = 2;
  o.learning_rate = 1e-2f;
  return o;
}

}  // namespace

TEST_CASE("refiner training lowers the loss on synthetic figures, resumes, and refines", "[refiner][training]") {
  const fs::path dir = fs::temp_directory_path() / "patchseg_refiner_training_test";
  write_refiner_dataset(dir, 2);
  RefinerTrainingOptions o = small_refiner_options(dir);
  const RefinerTrainingResult r = train_refiner(o);
  CHECK(r.train_meshes == 2);
  CHECK(r.skipped_meshes == 0);
  CHECK(r.last.epoch == o.epochs);
  INFO("loss " << r.first.loss << " -> " << r.last.loss << ", area accuracy " << r.first.accuracy << " -> "
               << r.last.accuracy);
  CHECK(r.last.loss < 0.6 * r.first.loss);
  CHECK(r.last.accuracy > r.first.accuracy);

  SECTION("the refiner exists now: a fresh run is refused, a resumed one goes on from its epoch") {
    CHECK_THROWS_AS(train_refiner(o), UsageError);
    o.resume = true;
    o.epochs += 2;
    const RefinerTrainingResult resumed = train_refiner(o);
    CHECK(resumed.first_epoch == r.last.epoch);
    CHECK(resumed.last.epoch == o.epochs);
  }
  SECTION("the trained refiner gives every vertex of a body probabilities summing to 1") {
    cl::DeviceContext context = cl::DeviceContext::from_options({});
    Refiner refiner(context, o.out);
    const ValidatedMesh mesh = load_mesh((dir / "data" / "train" / "pose1.obj").string());
    const BodyMesh body = extract_body(mesh);
    VertexProbabilities p(static_cast<std::size_t>(body.mesh.num_vertices()), 8);
    for (std::size_t v = 0; v < p.rows(); ++v) std::fill(p.row(v), p.row(v) + 8, 0.125f);
    const VertexProbabilities refined = refiner.refine(body.mesh, p);
    REQUIRE(refined.rows() == p.rows());
    for (std::size_t v = 0; v < refined.rows(); ++v)
      CHECK(std::accumulate(refined.row(v), refined.row(v) + 8, 0.0) == Approx(1.0).margin(1e-5));
  }
  fs::remove_all(dir);
}

TEST_CASE("refiner training names what is missing or malformed", "[refiner][training]") {
  const fs::path dir = fs::temp_directory_path() / "patchseg_refiner_training_errors";
  write_refiner_dataset(dir, 1);
  RefinerTrainingOptions o = small_refiner_options(dir);
  o.epochs = 1;
  SECTION("no predictions folder") {
    o.predictions = (dir / "nowhere").string();
    CHECK_THROWS_WITH(train_refiner(o), Catch::Contains("nowhere") && Catch::Contains("no such predictions folder"));
  }
  SECTION("no mesh with probabilities") {
    fs::remove(probabilities_path(o.predictions, "pose1"));
    CHECK_THROWS_AS(train_refiner(o), InputError);
  }
  SECTION("probabilities of another vertex count") {
    const std::vector<float> p(16, 0.125f);
    write_npy_float32(probabilities_path(o.predictions, "pose1"), p.data(), 2, 8);
    CHECK_THROWS_WITH(train_refiner(o), Catch::Contains("pose1.probabilities.npy") &&
                                            Catch::Contains("one row per vertex of the mesh file"));
  }
  SECTION("resuming nothing") {
    o.resume = true;
    CHECK_THROWS_WITH(train_refiner(o), Catch::Contains("no refiner to resume"));
  }
  fs::remove_all(dir);
}

}  // namespace patchseg::pipeline
