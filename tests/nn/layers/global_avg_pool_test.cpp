#include "nn/layers/global_avg_pool.hpp"

#include "nn/layers/reference/global_avg_pool_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

TEST_CASE("global_avg_pool forward and backward match the reference", "[nn][pool]") {
  const OpDescription& op = global_avg_pool_description();
  std::uint64_t seed = 900;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    GlobalAvgPool pool(device());
    const Shape in{s.n, s.c, s.h, s.w};
    const auto x = random_values(in.count(), op.input_min, op.input_max, ++seed);
    const Tensor x_dev = make_tensor(in, x);
    const Tensor& y = pool.forward(x_dev, Mode::kTrain);
    CHECK(y.shape() == Shape{s.n, s.c, 1, 1});
    check_close(label + " forward", y.download(), reference::global_avg_pool_forward(to_double(x), s.n, s.c, s.h, s.w),
                op.forward);
    const auto dy = random_values(y.size(), -1, 1, ++seed);
    const Tensor dy_dev = make_tensor(y.shape(), dy);
    check_close(label + " backward", pool.backward(dy_dev).download(),
                reference::global_avg_pool_backward(to_double(dy), s.h, s.w), op.backward);
  }
}

TEST_CASE("global_avg_pool of a constant plane is the constant", "[nn][pool]") {
  GlobalAvgPool pool(device());
  const Tensor x = make_tensor({1, 2, 3, 3}, {2, 2, 2, 2, 2, 2, 2, 2, 2, -1, 0, 1, -1, 0, 1, -1, 0, 1});
  CHECK(pool.forward(x, Mode::kEval).download() == std::vector<float>{2, 0});
}

TEST_CASE("global_avg_pool reference backward matches finite differences", "[nn][pool][gradient]") {
  const OpDescription& op = global_avg_pool_description();
  for (const OpCase& s : op.gradient_cases) {
    const auto x = random_doubles(static_cast<std::size_t>(s.n) * s.c * s.h * s.w, -1, 1, 91);
    const auto r = random_doubles(static_cast<std::size_t>(s.n) * s.c, -1, 1, 92);
    check_finite_differences(
        op.name + " " + s.str(),
        [&](const std::vector<double>& v) { return dot(r, reference::global_avg_pool_forward(v, s.n, s.c, s.h, s.w)); },
        x, reference::global_avg_pool_backward(r, s.h, s.w));
  }
}
