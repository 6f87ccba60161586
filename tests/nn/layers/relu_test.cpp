#include "nn/layers/relu.hpp"

#include "nn/layers/reference/relu_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

TEST_CASE("relu forward and backward match the reference", "[nn][relu]") {
  const OpDescription& op = relu_description();
  std::uint64_t seed = 300;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    Relu relu(device());
    const Shape shape{s.n, s.c, s.h, s.w};
    const auto x = random_values(shape.count(), op.input_min, op.input_max, ++seed);
    const Tensor x_dev = make_tensor(shape, x);
    const Tensor& y = relu.forward(x_dev, Mode::kTrain);
    check_close(label + " forward", y.download(), reference::relu_forward(x), op.forward);
    const auto dy = random_values(shape.count(), -1, 1, ++seed);
    const Tensor dy_dev = make_tensor(shape, dy);
    check_close(label + " backward", relu.backward(dy_dev).download(), reference::relu_backward(x, dy), op.backward);
  }
}

TEST_CASE("relu reference backward matches finite differences", "[nn][relu][gradient]") {
  const OpDescription& op = relu_description();
  for (const OpCase& s : op.gradient_cases) {
    const std::size_t count = static_cast<std::size_t>(s.n) * s.c * s.h * s.w;
    auto x = random_doubles(count, op.input_min, op.input_max, 31);
    for (auto& v : x) v = v < 0 ? v - 0.01 : v + 0.01;  // keep away from the kink at 0
    const auto r = random_doubles(count, -1, 1, 32);
    check_finite_differences(
        op.name + " " + s.str(), [&](const std::vector<double>& v) { return dot(r, reference::relu_forward(v)); }, x,
        reference::relu_backward(x, r));
  }
}
