#include "nn/layers/conv2d.hpp"

#include "nn/layers/reference/conv2d_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

struct Conv2dOp {
  const OpDescription& op;
  Conv2dGeometry geometry;
};

std::vector<Conv2dOp> conv2d_ops() {
  return {{conv1x1_description(), {1, 1}},
          {conv1x1_stride2_description(), {1, 2}},
          {conv3x3_stride2_description(), {3, 2}}};
}

reference::Conv2dShape conv2d_shape(const OpCase& s, Conv2dGeometry g) {
  return {s.n, s.c, s.h, s.w, s.k, g.kernel_size, g.stride};
}

}  // namespace

TEST_CASE("conv2d forward and backward match the reference (1x1, 1x1 stride 2, 3x3 stride 2)", "[nn][conv2d]") {
  const GemmBackend backend = GENERATE(GemmBackend::kClblast, GemmBackend::kHostBlas);
  const ScopedGemmBackend scoped(backend);
  INFO("GEMM backend " << gemm_backend_name(backend));
  std::uint64_t seed = 700;
  for (const Conv2dOp& c : conv2d_ops()) {
    for (const OpCase& s : c.op.cases) {
      const std::string label = c.op.name + " " + s.str();
      const reference::Conv2dShape shape = conv2d_shape(s, c.geometry);
      Conv2d conv(device(), s.c, s.k, c.geometry, ++seed);
      const Shape in{s.n, s.c, s.h, s.w};
      const auto x = random_values(in.count(), c.op.input_min, c.op.input_max, ++seed);
      const auto w = random_values(conv.weight().value.size(), c.op.input_min, c.op.input_max, ++seed);
      const auto b = random_values(s.k, c.op.input_min, c.op.input_max, ++seed);
      conv.weight().value.upload(w);
      conv.bias().value.upload(b);
      const Tensor x_dev = make_tensor(in, x);
      const Tensor& y = conv.forward(x_dev, Mode::kTrain);
      CHECK(y.shape() == Shape{s.n, s.k, shape.out_h(), shape.out_w()});
      check_close(label + " forward", y.download(),
                  reference::conv2d_forward(to_double(x), shape, to_double(w), to_double(b)), c.op.forward);
      const auto dy = random_values(y.size(), c.op.input_min, c.op.input_max, ++seed);
      const Tensor dy_dev = make_tensor(y.shape(), dy);
      const Tensor& dx = conv.backward(dy_dev);
      const auto g = reference::conv2d_backward(to_double(x), shape, to_double(w), to_double(dy));
      check_close(label + " input grad", dx.download(), g.input, c.op.backward);
      check_close(label + " weight grad", conv.weight().grad.download(), g.weight, c.op.backward);
      check_close(label + " bias grad", conv.bias().grad.download(), g.bias, c.op.backward);
    }
  }
}

TEST_CASE("conv2d reference backward matches finite differences", "[nn][conv2d][gradient]") {
  for (const Conv2dOp& c : conv2d_ops()) {
    for (const OpCase& s : c.op.gradient_cases) {
      const std::string label = c.op.name + " " + s.str();
      const reference::Conv2dShape shape = conv2d_shape(s, c.geometry);
      const auto x = random_doubles(static_cast<std::size_t>(s.n) * s.c * s.h * s.w, -1, 1, 71);
      const auto w = random_doubles(
          static_cast<std::size_t>(s.k) * s.c * c.geometry.kernel_size * c.geometry.kernel_size, -1, 1, 72);
      const auto b = random_doubles(s.k, -1, 1, 73);
      const auto r = random_doubles(static_cast<std::size_t>(s.n) * s.k * shape.out_h() * shape.out_w(), -1, 1, 74);
      const auto g = reference::conv2d_backward(x, shape, w, r);
      check_finite_differences(
          label + " input",
          [&](const std::vector<double>& v) { return dot(r, reference::conv2d_forward(v, shape, w, b)); }, x, g.input);
      check_finite_differences(
          label + " weight",
          [&](const std::vector<double>& v) { return dot(r, reference::conv2d_forward(x, shape, v, b)); }, w, g.weight);
      check_finite_differences(
          label + " bias",
          [&](const std::vector<double>& v) { return dot(r, reference::conv2d_forward(x, shape, w, v)); }, b, g.bias);
    }
  }
}

TEST_CASE("conv2d without the input gradient still gives the weight gradients", "[nn][conv2d]") {
  const OpCase s{2, 3, 5, 5, 4};
  const Conv2dGeometry geometry{3, 2};
  Conv2d full(device(), s.c, s.k, geometry, 9), weights_only(device(), s.c, s.k, geometry, 9);
  weights_only.set_input_gradient(false);
  const Tensor x =
      make_tensor({s.n, s.c, s.h, s.w}, random_values(static_cast<std::size_t>(s.n) * s.c * s.h * s.w, -1, 1, 5));
  const Shape out = full.output_shape(x.shape());
  CHECK(out == Shape{2, 4, 3, 3});
  const Tensor dy = make_tensor(out, random_values(out.count(), -1, 1, 6));
  full.forward(x, Mode::kTrain);
  full.backward(dy);
  weights_only.forward(x, Mode::kTrain);
  CHECK_FALSE(weights_only.backward(dy).allocated());
  CHECK(weights_only.weight().grad.download() == full.weight().grad.download());
  CHECK(weights_only.bias().grad.download() == full.bias().grad.download());
}

TEST_CASE("conv2d rejects an even kernel, a stride below 1 and other input channels", "[nn][conv2d]") {
  CHECK_THROWS_AS(Conv2d(device(), 3, 4, Conv2dGeometry{2, 1}), patchseg::Error);
  CHECK_THROWS_AS(Conv2d(device(), 3, 4, Conv2dGeometry{1, 0}), patchseg::Error);
  Conv2d conv(device(), 3, 4, Conv2dGeometry{1, 2});
  const Tensor x = make_tensor({1, 2, 4, 4}, std::vector<float>(32, 1.0f));
  CHECK_THROWS_AS(conv.forward(x, Mode::kTrain), patchseg::Error);
  CHECK_THROWS_AS(conv.backward(x), patchseg::Error);
}
