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

TEST_CASE("dropout: the parts of a split batch draw the whole batch's mask", "[nn][dropout][data_parallel]") {
  const Shape whole{7, 3, 2, 5};
  const auto x = random_values(whole.count(), -1, 1, 21);
  Dropout one(device(), 0.4f, 11);
  const std::vector<float> expected = one.forward(make_tensor(whole, x), Mode::kTrain).download();
  // Samples 0..2 on one replica, 3..6 on another, both at the same step.
  std::vector<float> parts;
  for (const auto& [first, count] : {std::pair{0, 3}, std::pair{3, 4}}) {
    Dropout part(device(), 0.4f, 11);
    part.set_first_sample(static_cast<std::size_t>(first));
    const Shape shape{count, whole.c, whole.h, whole.w};
    const auto begin = x.begin() + static_cast<std::ptrdiff_t>(first * whole.sample_size());
    const std::vector<float> x_part(begin, begin + static_cast<std::ptrdiff_t>(shape.count()));
    const std::vector<float> y = part.forward(make_tensor(shape, x_part), Mode::kTrain).download();
    parts.insert(parts.end(), y.begin(), y.end());
  }
  CHECK(parts == expected);
  const std::vector<float> whole_mask = reference::dropout_mask(whole.count(), 0.4f, one.key(0));
  const std::vector<float> tail(whole_mask.begin() + static_cast<std::ptrdiff_t>(3 * whole.sample_size()),
                                whole_mask.end());
  CHECK(reference::dropout_mask(tail.size(), 0.4f, one.key(0), 3 * whole.sample_size()) == tail);
}
