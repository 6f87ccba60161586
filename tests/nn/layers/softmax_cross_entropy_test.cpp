#include "nn/layers/softmax_cross_entropy.hpp"

#include <cmath>

#include "nn/layers/reference/softmax_cross_entropy_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {
std::vector<int> random_labels(int rows, int classes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> label(0, classes - 1);
  std::vector<int> labels(rows);
  for (auto& l : labels) l = label(rng);
  return labels;
}
}  // namespace

TEST_CASE("softmax cross-entropy matches the reference", "[nn][softmax]") {
  const OpDescription& op = softmax_cross_entropy_description();
  std::uint64_t seed = 700;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    SoftmaxCrossEntropy loss(device());
    const Shape shape{s.n, s.k, 1, 1};
    const auto z = random_values(shape.count(), op.input_min, op.input_max, ++seed);
    const auto labels = random_labels(s.n, s.k, ++seed);
    const Tensor z_dev = make_tensor(shape, z);
    const float value = loss.forward(z_dev, labels);
    const auto want = reference::softmax_cross_entropy(to_double(z), s.n, s.k, labels);
    INFO(label);
    CHECK(op.forward.accepts(value, want.loss));
    check_close(label + " probabilities", loss.probabilities().download(), want.probabilities, op.forward);
    check_close(label + " gradient", loss.backward().download(), want.logits_grad, op.backward);
  }
}

TEST_CASE("softmax cross-entropy: analytic values and stability", "[nn][softmax]") {
  SoftmaxCrossEntropy loss(device());
  // Equal logits: p = 1/K and loss = log K, for any offset.
  for (float offset : {0.0f, 80.0f, -1.0e4f, 1.0e30f}) {
    const Tensor z = make_tensor(Shape{2, 8, 1, 1}, std::vector<float>(16, offset));
    const float value = loss.forward(z, {3, 7});
    INFO("offset " << offset);
    CHECK(std::isfinite(value));
    CHECK(value == Approx(std::log(8.0)).epsilon(1e-6));
    for (float p : loss.probabilities().download()) CHECK(p == Approx(0.125f).epsilon(1e-6));
  }
  // Logits far apart: no overflow, the loss is the gap to the label.
  const Tensor z = make_tensor(Shape{1, 2, 1, 1}, {1000.0f, 0.0f});
  CHECK(loss.forward(z, {1}) == Approx(1000.0f).epsilon(1e-6));
  CHECK(loss.forward(z, {0}) == Approx(0.0f).margin(1e-6));
  CHECK_THROWS_AS(loss.forward(z, {2}), patchseg::Error);
  CHECK_THROWS_AS(loss.forward(z, {0, 1}), patchseg::Error);
}

TEST_CASE("softmax cross-entropy reference gradient matches finite differences", "[nn][softmax][gradient]") {
  const OpDescription& op = softmax_cross_entropy_description();
  for (const OpCase& s : op.gradient_cases) {
    const auto z = random_doubles(static_cast<std::size_t>(s.n) * s.k, op.input_min, op.input_max, 81);
    const auto labels = random_labels(s.n, s.k, 82);
    check_finite_differences(
        op.name + " " + s.str(),
        [&](const std::vector<double>& v) { return reference::softmax_cross_entropy(v, s.n, s.k, labels).loss; }, z,
        reference::softmax_cross_entropy(z, s.n, s.k, labels).logits_grad);
  }
}
