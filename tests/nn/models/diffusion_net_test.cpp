// DiffusionNet (nn/models/diffusion_net.hpp): a double-precision model
// assembled from the layer references runs the same forward pass as the
// device; the device gradient of every parameter tensor matches central
// finite differences of the reference loss sum(r * logits), diffusion times
// included; checkpoints round-trip.

#include <filesystem>
#include <map>

#include "nn/diffusion_net_checkpoint.hpp"
#include "nn/layers/reference/linear_reference.hpp"
#include "nn/layers/reference/relu_reference.hpp"
#include "nn/layers/reference/spectral_diffusion_reference.hpp"
#include "nn/models/diffusion_net.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

// ||device - numeric||_2 <= kDiffusionNetGradientRelative ||numeric||_2 per
// tensor: float device passes through 2 blocks against double differences.
constexpr double kDiffusionNetGradientRelative = 2e-3;

struct DiffusionNetCase {
  int vertices = 9, eigenpairs = 5;
  DiffusionNetOptions options;
  std::vector<float> basis, eigenvalues, mass, features;
};

DiffusionNetCase small_diffusion_net_case() {
  DiffusionNetCase c;
  c.options.input_features = 3;
  c.options.width = 4;
  c.options.blocks = 2;
  c.options.classes = 3;
  c.options.min_initial_time = 0.05f;
  c.options.max_initial_time = 0.5f;
  c.options.seed = 7;
  c.basis = random_values(static_cast<std::size_t>(c.vertices) * c.eigenpairs, -1, 1, 31);
  c.eigenvalues = random_values(c.eigenpairs, 0, 4, 32);
  c.mass = random_values(c.vertices, 0.1f, 1, 33);
  // In (0, 1]: the first `classes` are read as probabilities.
  c.features = random_values(static_cast<std::size_t>(c.vertices) * c.options.input_features, 0.01f, 1, 34);
  return c;
}

// The reference forward pass from named parameter values.
std::vector<double> reference_diffusion_net(const DiffusionNetCase& c,
                                            const std::map<std::string, std::vector<double>>& p) {
  const int v = c.vertices, w = c.options.width;
  const std::vector<double> basis = to_double(c.basis), lambda = to_double(c.eigenvalues), mass = to_double(c.mass);
  std::vector<double> h = reference::linear_forward(to_double(c.features), v, c.options.input_features,
                                                    p.at("first.weight"), p.at("first.bias"), w);
  for (int b = 0; b < c.options.blocks; ++b) {
    const std::string prefix = "block" + std::to_string(b);
    const std::vector<double> d = reference::spectral_diffusion_forward(h, v, w, basis, c.eigenpairs, lambda, mass,
                                                                        p.at(prefix + ".diffusion.time"));
    std::vector<double> joined;
    for (int u = 0; u < v; ++u) {  // vertex
      joined.insert(joined.end(), h.begin() + static_cast<std::ptrdiff_t>(u) * w,
                    h.begin() + static_cast<std::ptrdiff_t>(u + 1) * w);
      joined.insert(joined.end(), d.begin() + static_cast<std::ptrdiff_t>(u) * w,
                    d.begin() + static_cast<std::ptrdiff_t>(u + 1) * w);
    }
    const std::vector<double> hidden = reference::relu_forward(
        reference::linear_forward(joined, v, 2 * w, p.at(prefix + ".mlp1.weight"), p.at(prefix + ".mlp1.bias"), w));
    const std::vector<double> update =
        reference::linear_forward(hidden, v, w, p.at(prefix + ".mlp2.weight"), p.at(prefix + ".mlp2.bias"), w);
    for (std::size_t i = 0; i < h.size(); ++i) h[i] += update[i];
  }
  std::vector<double> logits =
      reference::linear_forward(h, v, w, p.at("last.weight"), p.at("last.bias"), c.options.classes);
  if (c.options.correct_input_probabilities) {
    for (int u = 0; u < v; ++u)                    // vertex
      for (int k = 0; k < c.options.classes; ++k)  // class
        logits[static_cast<std::size_t>(u) * c.options.classes + k] += std::log(std::max<double>(
            c.features[static_cast<std::size_t>(u) * c.options.input_features + k], c.options.probability_floor));
  }
  return logits;
}

struct DeviceOperator {
  Tensor basis, eigenvalues, mass;
};

DeviceOperator upload_operator(const DiffusionNetCase& c) {
  return {make_tensor(Shape{c.vertices, c.eigenpairs, 1, 1}, c.basis),
          make_tensor(Shape{c.eigenpairs, 1, 1, 1}, c.eigenvalues), make_tensor(Shape{c.vertices, 1, 1, 1}, c.mass)};
}

double norm2(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x * x;
  return std::sqrt(s);
}

}  // namespace

TEST_CASE("diffusion net forward and parameter gradients match the double reference", "[nn][diffusion_net][gradient]") {
  const GemmBackend backend = GENERATE(GemmBackend::kClblast, GemmBackend::kHostBlas);
  const ScopedGemmBackend scoped(backend);
  const bool correcting = GENERATE(false, true);
  INFO((correcting ? "correcting" : "not correcting") << " the input probabilities");
  DiffusionNetCase c = small_diffusion_net_case();
  c.options.correct_input_probabilities = correcting;
  DiffusionNet model(device(), c.options);
  const DeviceOperator op = upload_operator(c);
  model.set_operator(op.basis, op.eigenvalues, op.mass);
  // The last layer starts at 0 when correcting: random, so that every gradient is exercised.
  for (const auto& [name, p] : model.named_parameters())
    if (name == "last.weight") p->value.upload(random_values(p->value.size(), -1, 1, 38));
  std::map<std::string, std::vector<double>> values;
  for (const auto& [name, p] : model.named_parameters()) values[name] = to_double(p->value.download());
  CHECK(values.size() == 2 + 5 * static_cast<std::size_t>(c.options.blocks) + 2);

  const Tensor x = make_tensor(Shape{c.vertices, c.options.input_features, 1, 1}, c.features);
  const Tensor& logits = model.forward(x, Mode::kTrain);
  REQUIRE(logits.shape() == Shape{c.vertices, c.options.classes, 1, 1});
  check_close("diffusion net forward", logits.download(), reference_diffusion_net(c, values), tolerances::kDeviceFloat);

  const auto r = random_doubles(logits.size(), -1, 1, 35);
  model.backward(make_tensor(logits.shape(), std::vector<float>(r.begin(), r.end())));
  for (const auto& [name, p] : model.named_parameters()) {
    INFO("parameter " << name);
    std::vector<double> numeric(values[name].size());
    for (std::size_t i = 0; i < numeric.size(); ++i) {
      auto shifted = values;
      const double h = tolerances::kFiniteDifferenceStep;
      shifted[name][i] += h;
      const double up = dot(r, reference_diffusion_net(c, shifted));
      shifted[name][i] -= 2 * h;
      const double down = dot(r, reference_diffusion_net(c, shifted));
      numeric[i] = (up - down) / (2 * h);
    }
    const std::vector<double> device_grad = to_double(p->grad.download());
    std::vector<double> difference(numeric.size());
    for (std::size_t i = 0; i < numeric.size(); ++i) difference[i] = device_grad[i] - numeric[i];
    CHECK(norm2(difference) <= kDiffusionNetGradientRelative * norm2(numeric) + 1e-6);
  }
}

TEST_CASE("diffusion net checkpoints round-trip parameters, moments and state", "[nn][diffusion_net]") {
  const DiffusionNetCase c = small_diffusion_net_case();
  DiffusionNet model(device(), c.options);
  const DeviceOperator op = upload_operator(c);
  model.set_operator(op.basis, op.eigenvalues, op.mass);
  const Tensor x = make_tensor(Shape{c.vertices, c.options.input_features, 1, 1}, c.features);
  Adam adam(device());
  const Tensor& logits = model.forward(x, Mode::kTrain);
  model.backward(make_tensor(logits.shape(), random_values(logits.size(), -1, 1, 36)));
  adam.step(model.parameters());
  DiffusionNetTrainingState state;
  state.epoch = 3;
  state.epochs = 10;
  state.adam_steps = adam.steps();
  state.inputs = R"({"eigenpairs":5})";
  const std::string path = (std::filesystem::temp_directory_path() / "patchseg_diffusion_net_test.psr").string();
  save_diffusion_net(path, model, &adam, state);

  DiffusionNetOptions other = c.options;
  other.seed = 99;  // different initial weights, same architecture
  DiffusionNet restored(device(), other);
  Adam restored_adam(device());
  const DiffusionNetCheckpoint checkpoint = read_diffusion_net(path);
  CHECK(checkpoint.training.epoch == 3);
  CHECK(checkpoint.training.inputs == state.inputs);
  restore_diffusion_net(checkpoint, path, restored, &restored_adam);
  CHECK(restored_adam.steps() == 1);
  const auto a = model.named_parameters();
  const auto b = restored.named_parameters();
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO(a[i].first);
    CHECK(a[i].second->value.download() == b[i].second->value.download());
    CHECK(adam.moments(*a[i].second).square == restored_adam.moments(*b[i].second).square);
  }

  DiffusionNetOptions wider = c.options;
  wider.width = 5;
  DiffusionNet mismatched(device(), wider);
  CHECK_THROWS_AS(restore_diffusion_net(checkpoint, path, mismatched, nullptr), patchseg::InputError);
  std::filesystem::remove(path);
}

TEST_CASE("an untrained diffusion net correcting its inputs returns their classes", "[nn][diffusion_net]") {
  const DiffusionNetCase c = small_diffusion_net_case();
  REQUIRE(c.options.correct_input_probabilities);
  DiffusionNet model(device(), c.options);
  const DeviceOperator op = upload_operator(c);
  model.set_operator(op.basis, op.eigenvalues, op.mass);
  const Tensor x = make_tensor(Shape{c.vertices, c.options.input_features, 1, 1}, c.features);
  const std::vector<float> logits = model.forward(x, Mode::kEval).download();
  std::vector<double> want(logits.size());
  for (int u = 0; u < c.vertices; ++u)
    for (int k = 0; k < c.options.classes; ++k)
      want[static_cast<std::size_t>(u) * c.options.classes + k] =
          std::log(c.features[static_cast<std::size_t>(u) * c.options.input_features + k]);
  check_close("untrained logits", logits, want, tolerances::kDeviceFloat);
}
