#include "nn/layers/dropout.hpp"

#include "nn/layers/reference/dropout_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

TEST_CASE("dropout draws the reference mask and applies it both ways", "[nn][dropout]") {
  const OpDescription& op = dropout_description();
  std::uint64_t seed = 1000;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    const float p = s.k / 100.0f;
    Dropout dropout(device(), p, ++seed);
    const Shape shape{s.n, s.c, s.h, s.w};
    for (std::uint64_t step = 0; step < 2; ++step) {
      const auto x = random_values(shape.count(), op.input_min, op.input_max, ++seed);
      const Tensor x_dev = make_tensor(shape, x);
      const auto mask = reference::dropout_mask(shape.count(), p, dropout.key(step));
      check_close(label + " forward", dropout.forward(x_dev, Mode::kTrain).download(),
                  reference::dropout_apply(x, mask), op.forward);
      const auto dy = random_values(shape.count(), -1, 1, ++seed);
      const Tensor dy_dev = make_tensor(shape, dy);
      check_close(label + " backward", dropout.backward(dy_dev).download(), reference::dropout_apply(dy, mask),
                  op.backward);
    }
    CHECK(dropout.steps() == 2);
  }
}

TEST_CASE("dropout: keep rate, scale, steps differ, evaluation is the identity", "[nn][dropout]") {
  const std::size_t count = 100000;
  const auto mask0 = reference::dropout_mask(count, 0.25f, reference::dropout_key(7, 0));
  const auto mask1 = reference::dropout_mask(count, 0.25f, reference::dropout_key(7, 1));
  std::size_t kept = 0, other = 0;
  for (float m : mask0) {
    kept += m == 1.0f / 0.75f;
    other += m != 0.0f && m != 1.0f / 0.75f;
  }
  CHECK(other == 0);
  // Binomial(100000, 0.75): standard deviation 137.
  CHECK(std::abs(static_cast<double>(kept) - 75000.0) < 700.0);
  CHECK(mask0 != mask1);
  CHECK(reference::dropout_key(7, 0) != reference::dropout_key(8, 0));

  Dropout dropout(device(), 0.5f, 3);
  const Shape shape{2, 3, 4, 5};
  const auto x = random_values(shape.count(), -1, 1, 9);
  const Tensor x_dev = make_tensor(shape, x);
  CHECK(dropout.forward(x_dev, Mode::kEval).download() == x);
  const Tensor dy = make_tensor(shape, x);
  CHECK(dropout.backward(dy).download() == x);
  CHECK(dropout.steps() == 0);
  CHECK_THROWS_AS(Dropout(device(), 1.0f, 1), patchseg::Error);
}
