#include "nn/layers/max_pool2x2.hpp"

#include <algorithm>
#include <numeric>

#include "nn/layers/reference/max_pool2x2_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

TEST_CASE("max_pool2x2 forward, argmax and backward match the reference", "[nn][pool]") {
  const OpDescription& op = max_pool2x2_description();
  std::uint64_t seed = 400;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    MaxPool2x2 pool(device());
    const Shape in{s.n, s.c, s.h, s.w};
    const auto x = random_values(in.count(), op.input_min, op.input_max, ++seed);
    const Tensor x_dev = make_tensor(in, x);
    const Tensor& y = pool.forward(x_dev, Mode::kTrain);
    CHECK(y.shape() == Shape{s.n, s.c, s.h / 2, s.w / 2});
    const auto want = reference::max_pool2x2_forward(x, s.n, s.c, s.h, s.w);
    check_close(label + " forward", y.download(), want.output, op.forward);
    CHECK(pool.argmax().read() == want.argmax);
    const auto dy = random_values(y.size(), -1, 1, ++seed);
    const Tensor dy_dev = make_tensor(y.shape(), dy);
    check_close(label + " backward", pool.backward(dy_dev).download(),
                reference::max_pool2x2_backward(want.argmax, dy, x.size()), op.backward);
  }
}

TEST_CASE("max_pool2x2 keeps the first of tied maxima", "[nn][pool]") {
  MaxPool2x2 pool(device());
  const Tensor x = make_tensor(Shape{1, 1, 2, 4}, {1, 3, 2, 2,  //
                                                   3, 0, 2, 1});
  const auto y = pool.forward(x, Mode::kEval).download();
  CHECK(y == std::vector<float>{3, 2});
  CHECK(pool.argmax().read() == std::vector<int>{1, 2});
}

TEST_CASE("max_pool2x2 reference backward matches finite differences", "[nn][pool][gradient]") {
  const OpDescription& op = max_pool2x2_description();
  for (const OpCase& s : op.gradient_cases) {
    // Distinct values 0.01 apart, shuffled: no ties within a finite-difference step.
    const std::size_t count = static_cast<std::size_t>(s.n) * s.c * s.h * s.w;
    std::vector<double> x(count);
    std::iota(x.begin(), x.end(), 0.0);
    std::mt19937_64 rng(41);
    std::shuffle(x.begin(), x.end(), rng);
    for (auto& v : x) v = v * 0.01 - 0.5;
    const auto forward = reference::max_pool2x2_forward(x, s.n, s.c, s.h, s.w);
    const auto rr = random_doubles(forward.output.size(), -1, 1, 42);
    check_finite_differences(
        op.name + " " + s.str(),
        [&](const std::vector<double>& v) {
          return dot(rr, reference::max_pool2x2_forward(v, s.n, s.c, s.h, s.w).output);
        },
        x, reference::max_pool2x2_backward(forward.argmax, rr, count));
  }
}
