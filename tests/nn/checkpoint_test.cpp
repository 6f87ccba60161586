// Checkpoints: a round trip restores every tensor, velocity and training
// field bit for bit; corrupted, truncated, foreign, future-version and
// mismatched files fail with an InputError naming the file and the problem;
// so does a model whose record of its inputs is missing or malformed.

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "host/core/binary_container.hpp"
#include "host/core/error.hpp"
#include "host/core/fnv1a.hpp"
#include "nn/checkpoint.hpp"
#include "nn/layers/softmax_cross_entropy.hpp"
#include "nn/models/resnet50.hpp"
#include "nn/models/vgg16.hpp"
#include "tests/nn/nn_test_support.hpp"
#include "tests/nn/training_test_support.hpp"
#include "tests/support/temp_path.hpp"
#include "tests/support/test_data_dir.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;
namespace fs = std::filesystem;

namespace {

fs::path checkpoint_temp_path(const std::string& name) {
  return patchseg::testing::temp_path("patchseg_checkpoint_test", name);
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// One SGD step, so velocities exist and batch-norm statistics moved.
void train_one_step(Network& model, Sgd& sgd) {
  SoftmaxCrossEntropy xent(device());
  const Shape in = model.input_shape(4);
  const Tensor x = make_tensor(in, random_values(in.count(), -1, 1, 31));
  model.set_mode(Mode::kTrain);
  xent.forward(model.forward(x), {0, 1, 2, 3});
  model.backward(xent.backward());
  sgd.step(model.parameters());
}

TrainingState sample_state() {
  TrainingState t;
  t.epoch = 3;
  t.epochs = 10;
  t.optimizer_steps = 123;
  t.samples_seen = 7872;
  std::mt19937_64 rng(5);
  rng.discard(17);
  std::ostringstream s;
  s << rng;
  t.sampler_rng = s.str();
  t.schedule = {ScheduleKind::kLinear, 0.01, 0.001};
  t.sgd = {0.01f, 0.8f, 1e-4f};
  t.batch_size = 64;
  t.samples_per_class = 5000;
  t.seed = 77;
  t.last_loss = 0.123456789012345;
  t.last_accuracy = 0.875;
  return t;
}

// Writes a valid checkpoint of a tiny model and returns its path.
fs::path write_sample(const std::string& name, const NetworkOptions& options) {
  const std::unique_ptr<Network> model = make_network(device(), options);
  Sgd sgd(device());
  train_one_step(*model, sgd);
  const fs::path p = checkpoint_temp_path(name);
  save_checkpoint(p.string(), *model, &sgd, sample_state());
  return p;
}

// A ResNet50 at width 1/8 on 8 x 8 x 8 grids.
NetworkOptions tiny_resnet50_options(std::uint64_t seed = 3) {
  NetworkOptions o = tiny_vgg16();
  o.architecture = Architecture::kResNet50;
  o.input_size = 8;
  o.seed = seed;
  return o;
}

void check_load_fails(const fs::path& p, const std::string& message_part) {
  Vgg16 model(device(), tiny_vgg16());
  Sgd sgd(device());
  INFO("expected: " << message_part);
  try {
    load_checkpoint(p.string(), model, &sgd);
    FAIL("loading " << p << " did not throw");
  } catch (const patchseg::InputError& e) {
    const std::string what = e.what();
    INFO("message: " << what);
    CHECK(e.path() == p.string());
    CHECK(what.rfind(p.string(), 0) == 0);
    CHECK(what.find(message_part) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("checkpoint round trip restores model, momentum and training state bit for bit", "[nn][checkpoint]") {
  Vgg16 a(device(), tiny_vgg16());
  Sgd sgd_a(device());
  train_one_step(a, sgd_a);
  const fs::path p = checkpoint_temp_path("round_trip.ckpt");
  const TrainingState state = sample_state();
  save_checkpoint(p.string(), a, &sgd_a, state);

  Vgg16Options other = tiny_vgg16();
  other.seed = 999;  // different initial weights
  Vgg16 b(device(), other);
  Sgd sgd_b(device());
  const TrainingState loaded = load_checkpoint(p.string(), b, &sgd_b);

  const auto sa = a.state_tensors(), sb = b.state_tensors();
  REQUIRE(sa.size() == sb.size());
  bool has_running_stats = false;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    INFO(sa[i].name);
    CHECK(sa[i].name == sb[i].name);
    CHECK(sa[i].tensor->download() == sb[i].tensor->download());
    has_running_stats |= sa[i].name.find("running_var") != std::string::npos;
  }
  CHECK(has_running_stats);
  const auto pa = a.named_parameters(), pb = b.named_parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    INFO(pa[i].first);
    REQUIRE(sgd_b.has_velocity(*pb[i].second));
    CHECK(sgd_a.velocity(*pa[i].second).download() == sgd_b.velocity(*pb[i].second).download());
  }
  CHECK(b.training_steps() == a.training_steps());
  CHECK(loaded.epoch == state.epoch);
  CHECK(loaded.epochs == state.epochs);
  CHECK(loaded.optimizer_steps == state.optimizer_steps);
  CHECK(loaded.samples_seen == state.samples_seen);
  CHECK(loaded.sampler_rng == state.sampler_rng);
  CHECK(loaded.schedule == state.schedule);
  CHECK(loaded.sgd.momentum == state.sgd.momentum);
  CHECK(loaded.sgd.weight_decay == state.sgd.weight_decay);
  CHECK(loaded.batch_size == state.batch_size);
  CHECK(loaded.samples_per_class == state.samples_per_class);
  CHECK(loaded.seed == state.seed);
  CHECK(loaded.last_loss == state.last_loss);
  CHECK(loaded.last_accuracy == state.last_accuracy);

  const Checkpoint c = read_checkpoint(p.string());
  CHECK(architecture_differences(c.model, a.options()).empty());
  CHECK(c.model.seed == a.options().seed);
  CHECK(c.find("conv1_1.weight.velocity") != nullptr);
  CHECK(c.find("nonexistent") == nullptr);
}

TEST_CASE("checkpoint header layout and checksum", "[nn][checkpoint]") {
  const fs::path p = write_sample("layout.ckpt", tiny_vgg16());
  const std::string bytes = read_bytes(p);
  REQUIRE(bytes.size() > 40);
  CHECK(bytes.substr(0, 8) == std::string("PSGCKPT\0", 8));
  std::uint32_t version;
  std::uint64_t header, payload, hash;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&header, bytes.data() + 16, 8);
  std::memcpy(&payload, bytes.data() + 24, 8);
  std::memcpy(&hash, bytes.data() + 32, 8);
  CHECK(version == kCheckpointVersion);
  CHECK(40 + header + payload == bytes.size());
  CHECK(hash == patchseg::container_checksum(kCheckpointVersion, bytes.data() + 40, header + payload));
  CHECK(bytes[40] == '{');
  // Every tensor lies 64-byte aligned in the file.
  CHECK((40 + header) % 64 == 0);
  const nlohmann::json directory = nlohmann::json::parse(bytes.substr(40, header)).at("arrays");
  CHECK(directory.size() == nlohmann::json::parse(bytes.substr(40, header)).at("tensors").size());
  for (const nlohmann::json& a : directory) CHECK(a.at("offset").get<std::uint64_t>() % 64 == 0);
  // FNV-1a 64 of "a" (a published test vector).
  CHECK(fnv1a64("a", 1) == 0xaf63dc4c8601ec8cull);
}

TEST_CASE("corrupted, truncated and foreign checkpoints fail clearly", "[nn][checkpoint]") {
  const fs::path good = write_sample("good.ckpt", tiny_vgg16());
  const std::string bytes = read_bytes(good);

  SECTION("missing file") { check_load_fails(checkpoint_temp_path("missing.ckpt"), "cannot open"); }
  SECTION("a flipped payload byte") {
    std::string b = bytes;
    b[b.size() - 5] ^= 0x10;
    const fs::path p = checkpoint_temp_path("flipped.ckpt");
    write_bytes(p, b);
    check_load_fails(p, "checksum mismatch");
  }
  SECTION("a flipped header byte") {
    std::string b = bytes;
    b[60] ^= 0x01;
    const fs::path p = checkpoint_temp_path("flipped_header.ckpt");
    write_bytes(p, b);
    check_load_fails(p, "checksum mismatch");
  }
  SECTION("truncated in the payload, the header and the preamble, and empty") {
    for (const std::size_t size :
         {bytes.size() - 1, bytes.size() / 2, std::size_t{100}, std::size_t{39}, std::size_t{4}, std::size_t{0}}) {
      const fs::path p = checkpoint_temp_path("truncated_" + std::to_string(size) + ".ckpt");
      write_bytes(p, bytes.substr(0, size));
      check_load_fails(p, "truncated checkpoint");
    }
  }
  SECTION("trailing bytes") {
    const fs::path p = checkpoint_temp_path("trailing.ckpt");
    write_bytes(p, bytes + "xyz");
    check_load_fails(p, "3 unexpected trailing bytes");
  }
  SECTION("not a checkpoint") {
    const fs::path p = checkpoint_temp_path("foreign.ckpt");
    write_bytes(p, "# OBJ file\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    check_load_fails(p, "not a PatchSeg checkpoint");
  }
  SECTION("a tensor shape of negative dimensions whose product wraps to its count") {
    // Re-sealed with the header's new length and checksum, so that only the shape is wrong.
    std::uint64_t header_bytes = 0;
    std::memcpy(&header_bytes, bytes.data() + 16, 8);
    nlohmann::json header = nlohmann::json::parse(bytes.substr(40, header_bytes));
    nlohmann::json& tensor = header.at("tensors").at(0);
    const int channels = tensor.at("shape").at(1).get<int>();
    tensor["shape"] = {-1, -channels, 1, 1};  // (2^64 - 1)(2^64 - c) = c mod 2^64
    std::string header_text = header.dump(1);
    header_text.append((64 - (40 + header_text.size()) % 64) % 64, ' ');  // keeps the payload aligned
    std::string b = bytes.substr(0, 40) + header_text + bytes.substr(40 + header_bytes);
    const std::uint64_t new_header_bytes = header_text.size();
    std::memcpy(b.data() + 16, &new_header_bytes, 8);
    const std::uint64_t hash = patchseg::container_checksum(kCheckpointVersion, b.data() + 40, b.size() - 40);
    std::memcpy(b.data() + 32, &hash, 8);
    const fs::path p = checkpoint_temp_path("negative_shape.ckpt");
    write_bytes(p, b);
    check_load_fails(p, "negative dimension");
  }
  SECTION("a future format version") {
    std::string b = bytes;
    const std::uint32_t v = kCheckpointVersion + 1;
    std::memcpy(b.data() + 8, &v, 4);
    const fs::path p = checkpoint_temp_path("future.ckpt");
    write_bytes(p, b);
    check_load_fails(p, "format version " + std::to_string(kCheckpointVersion + 1) + " is not supported");
  }
}

TEST_CASE("a version-1 checkpoint of the previous release still loads", "[nn][checkpoint]") {
  // Written by the release before the binary container (tests/fuzz/write_seeds.cpp's tiny checkpoint).
  const std::string v1 = patchseg::testing::test_data_dir() + "/v1/tiny_width_0.03.psm";
  const std::string bytes = read_bytes(v1);
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  REQUIRE(version == 1);
  const Checkpoint c = read_checkpoint(v1);
  CHECK(c.model.width == 0.03);
  CHECK(c.model_training_steps == 12);
  CHECK(c.training.epoch == 1);
  CHECK(c.training.samples_seen == 96);
  CHECK(c.training.inputs == "{\"channels\":[\"agd\"]}");
  REQUIRE(c.tensors.size() == 4);
  CHECK(c.tensors[0].name == "conv1_1.bias");
  CHECK(c.tensors[0].values == std::vector<float>(8, 0.5f));
  CHECK(c.find("bn1_1.running_var")->values == std::vector<float>(8, 1.f));
  CHECK((c.find("fc8.weight")->shape == Shape{1, 1, 8, 15}));
  CHECK(c.find("fc8.weight")->values == std::vector<float>(120, -0.125f));
  CHECK(c.find("conv1_1.bias.velocity")->values == std::vector<float>(8, 0.f));

  // Written again, it is a current-version file with the same content.
  const fs::path p = checkpoint_temp_path("from_v1.psm");
  write_checkpoint(p.string(), c);
  const std::string rewritten = read_bytes(p);
  std::memcpy(&version, rewritten.data() + 8, 4);
  CHECK(version == kCheckpointVersion);
  const Checkpoint back = read_checkpoint(p.string());
  REQUIRE(back.tensors.size() == c.tensors.size());
  for (std::size_t i = 0; i < c.tensors.size(); ++i) {
    CHECK(back.tensors[i].name == c.tensors[i].name);
    CHECK(back.tensors[i].shape == c.tensors[i].shape);
    CHECK(back.tensors[i].values == c.tensors[i].values);
  }
  CHECK(back.training.inputs == c.training.inputs);
}

TEST_CASE("a damaged version-1 checkpoint fails clearly", "[nn][checkpoint]") {
  const std::string bytes = read_bytes(patchseg::testing::test_data_dir() + "/v1/tiny_width_0.03.psm");
  std::string flipped = bytes;
  flipped[bytes.size() - 3] ^= 0x40;
  const fs::path p = checkpoint_temp_path("v1_flipped.psm");
  write_bytes(p, flipped);
  check_load_fails(p, "checksum mismatch");
  write_bytes(p, bytes.substr(0, bytes.size() - 4));
  check_load_fails(p, "truncated checkpoint");
}

TEST_CASE("a checkpoint of another architecture fails naming the mismatch", "[nn][checkpoint]") {
  SECTION("another width") {
    Vgg16Options wide = tiny_vgg16();
    wide.width = 0.25;
    check_load_fails(write_sample("wide.ckpt", wide), "width 0.25 in the checkpoint, 0.125 in the model");
  }
  SECTION("without batch norm") {
    check_load_fails(write_sample("no_bn.ckpt", tiny_vgg16(8, false)),
                     "batch_norm false in the checkpoint, true in the model");
  }
  SECTION("other input channels") {
    check_load_fails(write_sample("channels.ckpt", tiny_vgg16(5)),
                     "input_channels 5 in the checkpoint, 8 in the model");
  }
  SECTION("a failed load leaves the model unchanged") {
    Vgg16Options wide = tiny_vgg16();
    wide.width = 0.25;
    const fs::path p = write_sample("wide2.ckpt", wide);
    Vgg16 model(device(), tiny_vgg16());
    const std::vector<float> before = model.parameters()[0]->value.download();
    CHECK_THROWS_AS(load_checkpoint(p.string(), model, nullptr), patchseg::InputError);
    CHECK(model.parameters()[0]->value.download() == before);
  }
}

TEST_CASE("a ResNet50 checkpoint round trip restores every tensor; a VGG16 refuses it", "[nn][checkpoint][resnet50]") {
  const fs::path p = write_sample("resnet50.ckpt", tiny_resnet50_options());
  const Checkpoint c = read_checkpoint(p.string());
  CHECK(c.model.architecture == Architecture::kResNet50);
  CHECK(c.find("layer2_0_shortcut_bn.running_var") != nullptr);
  CHECK(c.find("layer4_2_conv3.weight.velocity") != nullptr);
  const std::string bytes = read_bytes(p);
  std::uint64_t header_bytes = 0;
  std::memcpy(&header_bytes, bytes.data() + 16, 8);
  const nlohmann::json header = nlohmann::json::parse(bytes.substr(40, header_bytes));
  CHECK(header.at("model").at("architecture") == "resnet50");
  CHECK(header.at("model").at("stage_channels").size() == 9);
  CHECK_FALSE(header.at("model").contains("pools"));

  ResNet50 model(device(), tiny_resnet50_options(999));
  Sgd sgd(device());
  load_checkpoint(p.string(), model, &sgd);
  for (const Network::NamedTensor& t : model.state_tensors()) {
    INFO(t.name);
    CHECK(t.tensor->download() == c.find(t.name)->values);
  }
  check_load_fails(p, "architecture resnet50 in the checkpoint, vgg16 in the model");
}

TEST_CASE("a checkpoint whose model names no architecture loads as VGG16", "[nn][checkpoint]") {
  const fs::path good = write_sample("unnamed_architecture.ckpt", tiny_vgg16());
  std::string bytes = read_bytes(good);
  std::uint64_t header_bytes = 0, payload_bytes = 0;
  std::memcpy(&header_bytes, bytes.data() + 16, 8);
  std::memcpy(&payload_bytes, bytes.data() + 24, 8);
  // Blanks in place of the field keep the JSON valid and every offset.
  const std::string field = "\"architecture\": \"vgg16\",";
  const std::size_t at = bytes.find(field, 40);
  REQUIRE(at < 40 + header_bytes);
  bytes.replace(at, field.size(), std::string(field.size(), ' '));
  const std::uint64_t checksum =
      patchseg::container_checksum(kCheckpointVersion, bytes.data() + 40, header_bytes + payload_bytes);
  std::memcpy(bytes.data() + 32, &checksum, 8);
  const fs::path p = checkpoint_temp_path("unnamed_architecture_edited.ckpt");
  write_bytes(p, bytes);
  const Checkpoint c = read_checkpoint(p.string());
  CHECK(c.model.architecture == Architecture::kVgg16);
  Vgg16 model(device(), tiny_vgg16());
  CHECK_NOTHROW(load_checkpoint(p.string(), model, nullptr));
}
