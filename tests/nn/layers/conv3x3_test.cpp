#include "nn/layers/conv3x3.hpp"

#include "nn/layers/reference/batch_norm2d_reference.hpp"
#include "nn/layers/reference/conv3x3_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

// Forward, input, weight and bias gradients of every case of the op's
// description against the double reference, with the process-wide
// algorithm and GEMM backend as they are, and the direct kernels' shape
// `shape` where given (the device's otherwise).
void check_cases_against_reference(const DirectKernelShape* shape) {
  const OpDescription& op = conv3x3_description();
  std::uint64_t seed = 100;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    Conv3x3 conv(device(), s.c, s.k, ++seed);
    if (shape != nullptr) conv.set_direct_kernel_shape(*shape);
    const Shape in{s.n, s.c, s.h, s.w};
    const auto x = random_values(in.count(), op.input_min, op.input_max, ++seed);
    const auto w = random_values(conv.weight().value.size(), op.input_min, op.input_max, ++seed);
    const auto b = random_values(s.k, op.input_min, op.input_max, ++seed);
    conv.weight().value.upload(w);
    conv.bias().value.upload(b);
    const Tensor x_dev = make_tensor(in, x);
    const Tensor& y = conv.forward(x_dev, Mode::kTrain);
    CHECK(y.shape() == Shape{s.n, s.k, s.h, s.w});
    const auto want = reference::conv3x3_forward(to_double(x), s.n, s.c, s.h, s.w, to_double(w), to_double(b), s.k);
    check_close(label + " forward", y.download(), want, op.forward);

    const auto dy = random_values(y.size(), op.input_min, op.input_max, ++seed);
    const Tensor dy_dev = make_tensor(y.shape(), dy);
    const Tensor& dx = conv.backward(dy_dev);
    const auto g = reference::conv3x3_backward(to_double(x), s.n, s.c, s.h, s.w, to_double(w), s.k, to_double(dy));
    check_close(label + " input grad", dx.download(), g.input, op.backward);
    check_close(label + " weight grad", conv.weight().grad.download(), g.weight, op.backward);
    check_close(label + " bias grad", conv.bias().grad.download(), g.bias, op.backward);
  }
}

}  // namespace

TEST_CASE("conv3x3 forward and backward match the reference", "[nn][conv]") {
  const GemmBackend backend = GENERATE(GemmBackend::kClblast, GemmBackend::kHostBlas);
  const ConvAlgorithm algorithm = GENERATE(ConvAlgorithm::kIm2col, ConvAlgorithm::kWinograd, ConvAlgorithm::kDirect);
  const ScopedGemmBackend scoped(backend);
  PATCHSEG_SKIP_UNLESS_RUNS(scoped);
  const ScopedConvAlgorithm scoped_algorithm(algorithm);
  INFO("GEMM backend " << gemm_backend_name(backend) << ", " << conv_algorithm_name(algorithm));
  check_cases_against_reference(nullptr);
}

// The device picks the direct kernels' shape (16 channels a rows work-item
// and 16 gradient lanes with 512-bit vectors, 6 and 8 with 256-bit ones);
// each, and a rows block that divides no padded channel count, must give the
// reference's results on any device.
TEST_CASE("conv3x3 direct kernels give the reference in every register blocking", "[nn][conv]") {
  const DirectKernelShape shape =
      GENERATE(DirectKernelShape{16, 16}, DirectKernelShape{6, 8}, DirectKernelShape{5, 16}, DirectKernelShape{16, 8});
  const ScopedConvAlgorithm scoped_algorithm(ConvAlgorithm::kDirect);
  INFO("rows channels " << shape.row_channels << ", gradient lanes " << shape.gradient_lanes);
  check_cases_against_reference(&shape);
}

TEST_CASE("conv3x3 rejects a direct kernel shape it has no kernel for", "[nn][conv]") {
  Conv3x3 conv(device(), 2, 3);
  CHECK_THROWS_WITH(conv.set_direct_kernel_shape({0, 16}), Catch::Contains("1 to 16 output channels"));
  CHECK_THROWS_WITH(conv.set_direct_kernel_shape({17, 16}), Catch::Contains("1 to 16 output channels"));
  CHECK_THROWS_WITH(conv.set_direct_kernel_shape({16, 4}), Catch::Contains("8 or 16 lanes"));
}

TEST_CASE("conv3x3 reference backward matches finite differences", "[nn][conv][gradient]") {
  const OpDescription& op = conv3x3_description();
  std::uint64_t seed = 200;
  for (const OpCase& s : op.gradient_cases) {
    const std::size_t nx = static_cast<std::size_t>(s.n) * s.c * s.h * s.w;
    const auto x = random_doubles(nx, op.input_min, op.input_max, ++seed);
    const auto w = random_doubles(static_cast<std::size_t>(s.k) * s.c * 9, -1, 1, ++seed);
    const auto b = random_doubles(s.k, -1, 1, ++seed);
    const auto r = random_doubles(static_cast<std::size_t>(s.n) * s.k * s.h * s.w, -1, 1, ++seed);
    const auto g = reference::conv3x3_backward(x, s.n, s.c, s.h, s.w, w, s.k, r);
    const std::string label = op.name + " " + s.str();
    check_finite_differences(
        label + " d/dx",
        [&](const std::vector<double>& v) {
          return dot(r, reference::conv3x3_forward(v, s.n, s.c, s.h, s.w, w, b, s.k));
        },
        x, g.input);
    check_finite_differences(
        label + " d/dW",
        [&](const std::vector<double>& v) {
          return dot(r, reference::conv3x3_forward(x, s.n, s.c, s.h, s.w, v, b, s.k));
        },
        w, g.weight);
    check_finite_differences(
        label + " d/db",
        [&](const std::vector<double>& v) {
          return dot(r, reference::conv3x3_forward(x, s.n, s.c, s.h, s.w, w, v, s.k));
        },
        b, g.bias);
  }
}

TEST_CASE("conv3x3 with a centred delta kernel copies its input", "[nn][conv]") {
  // K = C = 2, W[k][c] = [k == c] at the kernel centre, bias 0.5: y = x + 0.5.
  Conv3x3 conv(device(), 2, 2);
  std::vector<float> w(2 * 2 * 9, 0.0f);
  w[(0 * 2 + 0) * 9 + 4] = 1.0f;
  w[(1 * 2 + 1) * 9 + 4] = 1.0f;
  conv.weight().value.upload(w);
  conv.bias().value.upload({0.5f, 0.5f});
  const Shape in{3, 2, 5, 4};
  const auto x = random_values(in.count(), -1, 1, 7);
  const Tensor x_dev = make_tensor(in, x);
  const auto y = conv.forward(x_dev, Mode::kEval).download();
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(y[i] == x[i] + 0.5f);
}

TEST_CASE("conv3x3 algorithms are chosen by name", "[nn][conv]") {
  CHECK(parse_conv_algorithm("auto") == ConvAlgorithm::kAuto);
  CHECK(parse_conv_algorithm("im2col") == ConvAlgorithm::kIm2col);
  CHECK(parse_conv_algorithm("winograd") == ConvAlgorithm::kWinograd);
  CHECK(parse_conv_algorithm("winograd2x2") == ConvAlgorithm::kWinograd2x2);
  CHECK(parse_conv_algorithm("direct") == ConvAlgorithm::kDirect);
  CHECK_THROWS_WITH(parse_conv_algorithm("fft"),
                    Catch::Contains("expected auto, im2col, winograd, winograd2x2 or direct"));
  for (const ConvAlgorithm a : {ConvAlgorithm::kAuto, ConvAlgorithm::kIm2col, ConvAlgorithm::kWinograd,
                                ConvAlgorithm::kWinograd2x2, ConvAlgorithm::kDirect})
    CHECK(parse_conv_algorithm(conv_algorithm_name(a)) == a);
  const ConvAlgorithm before = conv_algorithm();
  {
    const ScopedConvAlgorithm scoped(ConvAlgorithm::kIm2col);
    CHECK(conv_algorithm() == ConvAlgorithm::kIm2col);
  }
  CHECK(conv_algorithm() == before);
}

TEST_CASE("conv3x3 rejects a wrong channel count", "[nn][conv]") {
  Conv3x3 conv(device(), 3, 4);
  const Tensor x(device(), Shape{1, 2, 4, 4});
  CHECK_THROWS_AS(conv.forward(x, Mode::kTrain), patchseg::Error);
  CHECK_THROWS_AS(Conv3x3(device(), 0, 4), patchseg::Error);
}

TEST_CASE("conv3x3 without input gradient gives the same parameter gradients", "[nn][conv]") {
  const ConvAlgorithm algorithm = GENERATE(ConvAlgorithm::kIm2col, ConvAlgorithm::kWinograd, ConvAlgorithm::kDirect);
  const ScopedConvAlgorithm scoped_algorithm(algorithm);
  INFO(conv_algorithm_name(algorithm));
  const Shape in{3, 5, 6, 8};
  Conv3x3 full(device(), 5, 4, 11), first(device(), 5, 4, 11);
  first.set_input_gradient(false);
  const auto x = random_values(in.count(), -1.0f, 1.0f, 12);
  const Tensor x_dev = make_tensor(in, x);
  const auto dy = random_values(Shape{3, 4, 6, 8}.count(), -1.0f, 1.0f, 13);
  const Tensor dy_dev = make_tensor({3, 4, 6, 8}, dy);
  full.forward(x_dev, Mode::kTrain);
  CHECK(full.backward(dy_dev).size() == in.count());
  first.forward(x_dev, Mode::kTrain);
  CHECK(first.backward(dy_dev).size() == 0);
  CHECK(first.weight().grad.download() == full.weight().grad.download());
  CHECK(first.bias().grad.download() == full.bias().grad.download());
}

TEST_CASE("conv3x3 of ones counts the neighbours inside the image", "[nn][conv]") {
  // W = 1 everywhere, x = 1, bias 0: y = C x (the 3 x 3 window's pixels inside the
  // image): 9 C inside, 6 C along an edge, 4 C at a corner; exact in float.
  const ConvAlgorithm algorithm = GENERATE(ConvAlgorithm::kIm2col, ConvAlgorithm::kWinograd, ConvAlgorithm::kDirect);
  const ScopedConvAlgorithm scoped_algorithm(algorithm);
  INFO(conv_algorithm_name(algorithm));
  const int c = 3, h = 6, w = 4;
  Conv3x3 conv(device(), c, 2);
  conv.weight().value.fill(1.0f);
  conv.bias().value.fill(0.0f);
  const Tensor x_dev = make_tensor({2, c, h, w}, std::vector<float>(2 * c * h * w, 1.0f));
  const auto y = conv.forward(x_dev, Mode::kEval).download();
  for (int i = 0; i < 2 * 2; ++i)
    for (int r = 0; r < h; ++r)
      for (int q = 0; q < w; ++q) {
        const int rows = 3 - (r == 0) - (r == h - 1);
        const int cols = 3 - (q == 0) - (q == w - 1);
        CHECK(y[(static_cast<std::size_t>(i) * h + r) * w + q] == static_cast<float>(c * rows * cols));
      }
}

TEST_CASE("conv3x3 fused with batch norm and ReLU matches the references in evaluation", "[nn][conv][bn]") {
  const GemmBackend backend = GENERATE(GemmBackend::kClblast, GemmBackend::kHostBlas);
  const ConvAlgorithm algorithm =
      GENERATE(ConvAlgorithm::kIm2col, ConvAlgorithm::kWinograd, ConvAlgorithm::kWinograd2x2, ConvAlgorithm::kDirect);
  const ScopedGemmBackend scoped(backend);
  PATCHSEG_SKIP_UNLESS_RUNS(scoped);
  const ScopedConvAlgorithm scoped_algorithm(algorithm);
  INFO("GEMM backend " << gemm_backend_name(backend) << ", " << conv_algorithm_name(algorithm));
  const OpDescription& op = conv3x3_description();
  std::uint64_t seed = 300;
  for (const OpCase& s : op.cases) {
    for (const bool with_bn : {true, false}) {
      const std::string label = op.name + (with_bn ? " + bn + relu " : " + relu ") + s.str();
      Conv3x3 conv(device(), s.c, s.k, ++seed);
      BatchNorm2d bn(device(), s.k);
      const Shape in{s.n, s.c, s.h, s.w};
      const auto x = random_values(in.count(), op.input_min, op.input_max, ++seed);
      const auto w = random_values(conv.weight().value.size(), op.input_min, op.input_max, ++seed);
      const auto b = random_values(s.k, op.input_min, op.input_max, ++seed);
      const auto gamma = random_values(s.k, 0.5f, 1.5f, ++seed);
      const auto beta = random_values(s.k, -0.5f, 0.5f, ++seed);
      const auto mean = random_values(s.k, -0.2f, 0.2f, ++seed);
      const auto var = random_values(s.k, 0.5f, 2.0f, ++seed);
      conv.weight().value.upload(w);
      conv.bias().value.upload(b);
      bn.gamma().value.upload(gamma);
      bn.beta().value.upload(beta);
      bn.running_mean().upload(mean);
      bn.running_var().upload(var);
      const Tensor& y = conv.forward_eval_bn_relu(make_tensor(in, x), with_bn ? &bn : nullptr);
      CHECK(y.shape() == Shape{s.n, s.k, s.h, s.w});
      std::vector<double> want =
          reference::conv3x3_forward(to_double(x), s.n, s.c, s.h, s.w, to_double(w), to_double(b), s.k);
      if (with_bn) {
        want = reference::batch_norm2d_forward(want, s.n, s.k, s.h, s.w, to_double(gamma), to_double(beta),
                                               to_double(mean), to_double(var), false, bn.options().eps,
                                               bn.options().momentum)
                   .output;
      }
      for (double& v : want) v = std::max(v, 0.0);
      const bool winograd4x4 = algorithm == ConvAlgorithm::kWinograd && s.h % 4 == 0 && s.w % 4 == 0;
      check_close(label, y.download(), want, winograd4x4 ? tolerances::kWinograd4x4 : op.forward);
      CHECK_THROWS_WITH(conv.backward(y), Catch::Contains("before forward"));
    }
  }
  Conv3x3 conv(device(), 2, 3);
  BatchNorm2d other(device(), 4);
  CHECK_THROWS_WITH(conv.forward_eval_bn_relu(make_tensor({1, 2, 4, 4}, std::vector<float>(32, 0.0f)), &other),
                    Catch::Contains("batch norm of 4 channels"));
}
