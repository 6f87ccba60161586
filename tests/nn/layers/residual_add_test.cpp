#include "nn/layers/residual_add.hpp"

#include "nn/layers/reference/residual_add_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

// k of the op's cases: 1 with the ReLU after the sum, 0 without.
TEST_CASE("residual_add forward and backward match the reference", "[nn][residual]") {
  const OpDescription& op = residual_add_description();
  std::uint64_t seed = 800;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    const bool relu = s.k == 1;
    ResidualAdd add(device(), relu);
    const Shape shape{s.n, s.c, s.h, s.w};
    const auto a = random_values(shape.count(), op.input_min, op.input_max, ++seed);
    const auto b = random_values(shape.count(), op.input_min, op.input_max, ++seed);
    const Tensor a_dev = make_tensor(shape, a), b_dev = make_tensor(shape, b);
    const Tensor& y = add.forward(a_dev, b_dev);
    const auto want = reference::residual_add_forward(a, b, relu);
    check_close(label + " forward", y.download(), want, op.forward);
    const auto dy = random_values(shape.count(), -1, 1, ++seed);
    const Tensor dy_dev = make_tensor(shape, dy);
    check_close(label + " backward", add.backward(dy_dev).download(), reference::residual_add_backward(want, dy, relu),
                op.backward);
  }
}

TEST_CASE("residual_add reference backward matches finite differences in both summands", "[nn][residual][gradient]") {
  const OpDescription& op = residual_add_description();
  for (const OpCase& s : op.gradient_cases) {
    const bool relu = s.k == 1;
    const std::size_t count = static_cast<std::size_t>(s.n) * s.c * s.h * s.w;
    // Sums at least 0.1 from the ReLU's kink: a step cannot cross it.
    auto a = random_doubles(count, -1, 1, 81);
    const auto b = random_doubles(count, -1, 1, 82);
    for (std::size_t i = 0; i < count; ++i)
      if (std::abs(a[i] + b[i]) < 0.1) a[i] += 0.2;
    const auto r = random_doubles(count, -1, 1, 83);
    const auto g = reference::residual_add_backward(reference::residual_add_forward(a, b, relu), r, relu);
    check_finite_differences(
        op.name + " a " + s.str(),
        [&](const std::vector<double>& v) { return dot(r, reference::residual_add_forward(v, b, relu)); }, a, g);
    check_finite_differences(
        op.name + " b " + s.str(),
        [&](const std::vector<double>& v) { return dot(r, reference::residual_add_forward(a, v, relu)); }, b, g);
  }
}

TEST_CASE("residual_add rejects summands of two shapes and a backward before forward", "[nn][residual]") {
  ResidualAdd add(device(), true);
  const Tensor a = make_tensor({1, 2, 2, 2}, std::vector<float>(8, 1.0f));
  const Tensor b = make_tensor({1, 2, 4, 1}, std::vector<float>(8, 1.0f));
  CHECK_THROWS_AS(add.backward(a), patchseg::Error);
  CHECK_THROWS_AS(add.forward(a, b), patchseg::Error);
}
