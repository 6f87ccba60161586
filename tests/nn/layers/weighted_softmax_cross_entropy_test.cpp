#include "nn/layers/weighted_softmax_cross_entropy.hpp"

#include "nn/layers/reference/weighted_softmax_cross_entropy_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

std::vector<int> weighted_xent_labels(int rows, int classes, std::uint64_t seed) {
  std::vector<int> labels(rows);
  std::mt19937_64 rng(seed);
  for (int& l : labels) l = static_cast<int>(rng() % static_cast<std::uint64_t>(classes));
  return labels;
}

}  // namespace

TEST_CASE("weighted softmax cross-entropy matches the reference", "[nn][softmax][weighted]") {
  const OpDescription& op = softmax_cross_entropy_description();
  std::uint64_t seed = 1300;
  for (const OpCase& s : op.cases) {
    const std::string label = "weighted " + op.name + " " + s.str();
    const int classes = s.c * s.h * s.w;
    const auto z = random_values(static_cast<std::size_t>(s.n) * classes, op.input_min, op.input_max, ++seed);
    const auto w = random_values(s.n, 0, 1, ++seed);
    const auto labels = weighted_xent_labels(s.n, classes, ++seed);
    WeightedSoftmaxCrossEntropy loss(device());
    const Tensor logits = make_tensor(Shape{s.n, s.c, s.h, s.w}, z);
    const Tensor weights = make_tensor(Shape{s.n, 1, 1, 1}, w);
    const float value = loss.forward(logits, labels, weights);
    const auto want = reference::weighted_softmax_cross_entropy(to_double(z), s.n, classes, labels, to_double(w));
    CHECK(op.forward.accepts(value, want.loss));
    check_close(label + " probabilities", loss.probabilities().download(), want.probabilities, op.forward);
    check_close(label + " grad", loss.backward().download(), want.logits_grad, op.backward);
  }
}

TEST_CASE("weighted softmax cross-entropy: equal weights 1/N are the mean loss, zero weights drop rows",
          "[nn][softmax][weighted]") {
  const Tensor logits = make_tensor(Shape{2, 3, 1, 1}, {0.0f, 1.0f, 2.0f, 5.0f, -1.0f, 0.0f});
  WeightedSoftmaxCrossEntropy loss(device());
  const Tensor halves = make_tensor(Shape{2, 1, 1, 1}, {0.5f, 0.5f});
  const auto mean = reference::softmax_cross_entropy(to_double(logits.download()), 2, 3, {2, 1});
  CHECK(loss.forward(logits, {2, 1}, halves) == Approx(mean.loss));
  const Tensor first_only = make_tensor(Shape{2, 1, 1, 1}, {1.0f, 0.0f});
  CHECK(loss.forward(logits, {2, 1}, first_only) == Approx(std::log(1 + std::exp(-1.0) + std::exp(-2.0))));
  const std::vector<float> g = loss.backward().download();
  CHECK(g[3] == 0.0f);
  CHECK(g[4] == 0.0f);
  CHECK(g[5] == 0.0f);
  CHECK_THROWS_AS(loss.forward(logits, {2, 3}, halves), patchseg::Error);
  CHECK_THROWS_AS(loss.forward(logits, {2}, halves), patchseg::Error);
}

TEST_CASE("weighted softmax cross-entropy reference gradient matches finite differences",
          "[nn][softmax][weighted][gradient]") {
  const int rows = 4, classes = 5;
  const auto z = random_doubles(static_cast<std::size_t>(rows) * classes, -2, 2, 71);
  const auto w = random_doubles(rows, 0, 1, 72);
  const auto labels = weighted_xent_labels(rows, classes, 73);
  const auto r = reference::weighted_softmax_cross_entropy(z, rows, classes, labels, w);
  check_finite_differences(
      "weighted softmax cross-entropy d/dz",
      [&](const std::vector<double>& v) {
        return reference::weighted_softmax_cross_entropy(v, rows, classes, labels, w).loss;
      },
      z, r.logits_grad);
}
