#include "nn/layers/linear.hpp"

#include "nn/layers/reference/linear_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

TEST_CASE("linear forward and backward match the reference", "[nn][linear]") {
  const GemmBackend backend = GENERATE(GemmBackend::kClblast, GemmBackend::kHostBlas);
  const ScopedGemmBackend scoped(backend);
  PATCHSEG_SKIP_UNLESS_RUNS(scoped);
  INFO("GEMM backend " << gemm_backend_name(backend));
  const OpDescription& op = linear_description();
  std::uint64_t seed = 500;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    const int f = s.c * s.h * s.w;
    Linear fc(device(), f, s.k, ++seed);
    const Shape in{s.n, s.c, s.h, s.w};
    const auto x = random_values(in.count(), op.input_min, op.input_max, ++seed);
    const auto w = random_values(fc.weight().value.size(), op.input_min, op.input_max, ++seed);
    const auto b = random_values(s.k, op.input_min, op.input_max, ++seed);
    fc.weight().value.upload(w);
    fc.bias().value.upload(b);
    const Tensor x_dev = make_tensor(in, x);
    const Tensor& y = fc.forward(x_dev, Mode::kTrain);
    CHECK(y.shape() == Shape{s.n, s.k, 1, 1});
    check_close(label + " forward", y.download(),
                reference::linear_forward(to_double(x), s.n, f, to_double(w), to_double(b), s.k), op.forward);
    const auto dy = random_values(y.size(), -1, 1, ++seed);
    const Tensor dy_dev = make_tensor(y.shape(), dy);
    const Tensor& dx = fc.backward(dy_dev);
    CHECK(dx.shape() == in);
    const auto g = reference::linear_backward(to_double(x), s.n, f, to_double(w), s.k, to_double(dy));
    check_close(label + " input grad", dx.download(), g.input, op.backward);
    check_close(label + " weight grad", fc.weight().grad.download(), g.weight, op.backward);
    check_close(label + " bias grad", fc.bias().grad.download(), g.bias, op.backward);
  }
}

TEST_CASE("linear reference backward matches finite differences", "[nn][linear][gradient]") {
  const OpDescription& op = linear_description();
  for (const OpCase& s : op.gradient_cases) {
    const int f = s.c * s.h * s.w;
    const auto x = random_doubles(static_cast<std::size_t>(s.n) * f, -1, 1, 51);
    const auto w = random_doubles(static_cast<std::size_t>(s.k) * f, -1, 1, 52);
    const auto b = random_doubles(s.k, -1, 1, 53);
    const auto r = random_doubles(static_cast<std::size_t>(s.n) * s.k, -1, 1, 54);
    const auto g = reference::linear_backward(x, s.n, f, w, s.k, r);
    const std::string label = op.name + " " + s.str();
    check_finite_differences(
        label + " d/dx",
        [&](const std::vector<double>& v) { return dot(r, reference::linear_forward(v, s.n, f, w, b, s.k)); }, x,
        g.input);
    check_finite_differences(
        label + " d/dW",
        [&](const std::vector<double>& v) { return dot(r, reference::linear_forward(x, s.n, f, v, b, s.k)); }, w,
        g.weight);
    check_finite_differences(
        label + " d/db",
        [&](const std::vector<double>& v) { return dot(r, reference::linear_forward(x, s.n, f, w, v, s.k)); }, b,
        g.bias);
  }
}

TEST_CASE("linear rejects a wrong input size", "[nn][linear]") {
  Linear fc(device(), 12, 3);
  const Tensor x(device(), Shape{2, 3, 2, 1});
  CHECK_THROWS_AS(fc.forward(x, Mode::kTrain), patchseg::Error);
}
