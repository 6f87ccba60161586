#include "tests/support/op_description.hpp"

#include <cmath>

namespace patchseg::nn {

bool Tolerance::accepts(double got, double want) const { return std::abs(got - want) <= abs + rel * std::abs(want); }

std::string OpCase::str() const {
  return "n=" + std::to_string(n) + " c=" + std::to_string(c) + " h=" + std::to_string(h) + " w=" + std::to_string(w) +
         " k=" + std::to_string(k);
}

namespace {

double elements(const OpCase& s) { return static_cast<double>(s.n) * s.c * s.h * s.w; }
constexpr double kFloat = 4.0;

// The shapes of a Conv2d op (nn/layers/conv2d.hpp): the edge sizes of
// conv3x3's cases; odd sizes make a strided op's last output row and column
// read the zero border.
OpDescription conv2d_description(const std::string& name) {
  OpDescription op;
  op.name = name;
  op.cases = {{1, 1, 1, 1, 1},   {1, 3, 5, 7, 2},   {2, 5, 7, 3, 13},
              {3, 7, 11, 13, 5}, {2, 31, 8, 8, 16}, {2, 4, 3, 16, 20}};
  op.gradient_cases = {{2, 3, 5, 4, 2}, {1, 2, 3, 3, 3}};
  op.benchmark_case = {64, 64, 32, 32, 64};
  return op;
}

// Output pixels of a stride-2 op: ceil(H / 2) x ceil(W / 2) per image.
double stride2_pixels(const OpCase& s) { return static_cast<double>(s.n) * ((s.h + 1) / 2) * ((s.w + 1) / 2); }

}  // namespace

const OpDescription& conv3x3_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "conv3x3";
    // Odd sizes run im2col under every algorithm, even ones Winograd where chosen
    // (in inference F(4x4) for multiples of 4: {2, 31, 8, 8, 16}, one tile an image
    // in {2, 5, 4, 4, 3}, 3 x 2 tiles in {1, 3, 12, 8, 6}); the direct kernels:
    // pixels in lanes for rows of 16 ({2, 4, 3, 16, 20}, with a partial second
    // block of 16 channels) and pairs of rows of 8 ({2, 31, 8, 8, 16}), channels
    // in lanes for the others (a row of 8 with an odd height too).
    op.cases = {{1, 1, 1, 1, 1},   {1, 3, 5, 7, 2}, {2, 5, 7, 3, 13}, {3, 7, 11, 13, 5},
                {2, 31, 8, 8, 16}, {1, 1, 2, 2, 1}, {2, 3, 4, 6, 5},  {3, 6, 10, 4, 7},
                {2, 4, 3, 16, 20}, {1, 3, 3, 8, 5}, {2, 5, 4, 4, 3},  {1, 3, 12, 8, 6}};
    op.gradient_cases = {{2, 3, 4, 5, 2}, {1, 2, 3, 3, 3}};
    op.benchmark_case = {64, 64, 32, 32, 64};
    op.flops = [](const OpCase& s) { return 2.0 * s.n * s.k * s.h * s.w * s.c * 9.0; };
    op.bytes = [](const OpCase& s) {
      return kFloat * (elements(s) + static_cast<double>(s.n) * s.k * s.h * s.w + s.k * s.c * 9.0);
    };
    return op;
  }();
  return d;
}

const OpDescription& relu_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "relu";
    op.cases = {{1, 1, 1, 1}, {1, 1, 1, 63}, {1, 1, 1, 65}, {3, 5, 7, 11}, {2, 64, 32, 32}};
    op.gradient_cases = {{2, 3, 4, 5}};
    op.benchmark_case = {64, 64, 32, 32};
    op.forward = tolerances::kExact;
    op.backward = tolerances::kExact;
    op.flops = [](const OpCase& s) { return elements(s); };
    op.bytes = [](const OpCase& s) { return 2 * kFloat * elements(s); };
    return op;
  }();
  return d;
}

const OpDescription& max_pool2x2_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "max_pool2x2";
    op.cases = {{1, 1, 2, 2}, {1, 1, 3, 5}, {2, 3, 7, 6}, {3, 5, 13, 11}, {2, 16, 32, 32}};
    op.gradient_cases = {{2, 3, 5, 4}};
    op.benchmark_case = {64, 64, 32, 32};
    op.forward = tolerances::kExact;
    op.backward = tolerances::kExact;
    op.flops = [](const OpCase& s) { return 3.0 * s.n * s.c * (s.h / 2) * (s.w / 2); };
    op.bytes = [](const OpCase& s) { return kFloat * elements(s) * 1.5; };
    return op;
  }();
  return d;
}

const OpDescription& linear_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "linear";
    // c x h x w is the flattened input size; k the output features.
    op.cases = {{1, 1, 1, 1, 1}, {1, 7, 1, 1, 3}, {5, 3, 2, 2, 11}, {13, 67, 1, 1, 8}, {4, 32, 2, 2, 65}};
    op.gradient_cases = {{3, 2, 2, 2, 4}};
    op.benchmark_case = {64, 512, 1, 1, 4096};
    op.flops = [](const OpCase& s) { return 2.0 * s.n * s.c * s.h * s.w * s.k; };
    op.bytes = [](const OpCase& s) {
      return kFloat * (elements(s) + static_cast<double>(s.k) * s.c * s.h * s.w + s.n * s.k);
    };
    return op;
  }();
  return d;
}

const OpDescription& batch_norm2d_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "batch_norm2d";
    op.cases = {{2, 1, 1, 1}, {1, 3, 5, 7}, {3, 5, 7, 11}, {2, 7, 13, 3}, {5, 64, 8, 8}};
    op.gradient_cases = {{3, 2, 3, 2}, {2, 3, 1, 1}};
    op.benchmark_case = {64, 64, 32, 32};
    op.flops = [](const OpCase& s) { return 8.0 * elements(s); };
    op.bytes = [](const OpCase& s) { return 3 * kFloat * elements(s); };
    return op;
  }();
  return d;
}

const OpDescription& softmax_cross_entropy_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "softmax_cross_entropy";
    // n rows, k classes.
    op.cases = {{1, 1, 1, 1, 1}, {1, 1, 1, 1, 8}, {7, 1, 1, 1, 8}, {13, 1, 1, 1, 3}, {67, 1, 1, 1, 8}};
    op.gradient_cases = {{5, 1, 1, 1, 8}};
    op.benchmark_case = {64, 1, 1, 1, 8};
    op.input_min = -5.0f;
    op.input_max = 5.0f;
    op.flops = [](const OpCase& s) { return 4.0 * s.n * s.k; };
    op.bytes = [](const OpCase& s) { return 2 * kFloat * s.n * s.k; };
    return op;
  }();
  return d;
}

const OpDescription& dropout_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "dropout";
    // k is the drop probability in percent.
    op.cases = {{1, 1, 1, 1, 50}, {1, 1, 1, 65, 50}, {3, 5, 7, 11, 10}, {64, 512, 1, 1, 50}};
    op.benchmark_case = {64, 4096, 1, 1, 50};
    op.forward = tolerances::kExact;
    op.backward = tolerances::kExact;
    op.flops = [](const OpCase& s) { return elements(s); };
    op.bytes = [](const OpCase& s) { return 3 * kFloat * elements(s); };
    return op;
  }();
  return d;
}

const OpDescription& sgd_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "sgd";
    // n parameters of c elements each.
    op.cases = {{1, 1}, {3, 65}, {2, 1031}};
    op.benchmark_case = {1, 14'000'000};
    op.forward = tolerances::kDeviceFloat;
    op.flops = [](const OpCase& s) { return 5.0 * s.n * s.c; };
    op.bytes = [](const OpCase& s) { return 5 * kFloat * s.n * s.c; };
    return op;
  }();
  return d;
}

const OpDescription& adam_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "adam";
    // n parameters of c elements each.
    op.cases = {{1, 1}, {3, 65}, {2, 1031}};
    op.benchmark_case = {1, 14'000'000};
    op.forward = tolerances::kDeviceFloat;
    op.flops = [](const OpCase& s) { return 11.0 * s.n * s.c; };
    op.bytes = [](const OpCase& s) { return 7 * kFloat * s.n * s.c; };
    return op;
  }();
  return d;
}

const OpDescription& conv1x1_description() {
  static const OpDescription d = [] {
    OpDescription op = conv2d_description("conv1x1");
    op.flops = [](const OpCase& s) { return 2.0 * s.n * s.h * s.w * s.k * s.c; };
    op.bytes = [](const OpCase& s) { return kFloat * (elements(s) + static_cast<double>(s.n) * s.k * s.h * s.w); };
    return op;
  }();
  return d;
}

const OpDescription& spectral_diffusion_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "spectral_diffusion";
    // n vertices, c channels, k eigenpairs (h = w = 1).
    op.cases = {{1, 1, 1, 1, 1}, {7, 3, 1, 1, 5}, {67, 5, 1, 1, 13}, {131, 9, 1, 1, 31}, {300, 64, 1, 1, 64}};
    op.gradient_cases = {{6, 3, 1, 1, 4}, {5, 2, 1, 1, 5}};
    op.benchmark_case = {12'000, 64, 1, 1, 128};
    // Two V x K x C GEMMs, the mass and the decay.
    op.flops = [](const OpCase& s) { return 4.0 * s.n * s.k * s.c + s.n * s.c + 2.0 * s.k * s.c; };
    op.bytes = [](const OpCase& s) {
      return kFloat * (2.0 * s.n * s.c + static_cast<double>(s.n) * s.k + s.n + s.k + s.c);
    };
    return op;
  }();
  return d;
}

const OpDescription& conv1x1_stride2_description() {
  static const OpDescription d = [] {
    OpDescription op = conv2d_description("conv1x1_stride2");
    op.flops = [](const OpCase& s) { return 2.0 * stride2_pixels(s) * s.k * s.c; };
    op.bytes = [](const OpCase& s) { return kFloat * (elements(s) + stride2_pixels(s) * s.k); };
    return op;
  }();
  return d;
}

const OpDescription& conv3x3_stride2_description() {
  static const OpDescription d = [] {
    OpDescription op = conv2d_description("conv3x3_stride2");
    op.flops = [](const OpCase& s) { return 2.0 * stride2_pixels(s) * s.k * s.c * 9.0; };
    op.bytes = [](const OpCase& s) { return kFloat * (elements(s) + stride2_pixels(s) * s.k + s.k * s.c * 9.0); };
    return op;
  }();
  return d;
}

const OpDescription& residual_add_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "residual_add";
    op.cases = {{1, 1, 1, 1, 1}, {1, 1, 1, 63, 0}, {1, 1, 1, 65, 1}, {3, 5, 7, 11, 1}, {2, 64, 32, 32, 0}};
    op.gradient_cases = {{2, 3, 4, 5, 1}, {2, 3, 4, 5, 0}};
    op.benchmark_case = {64, 256, 32, 32, 1};
    op.forward = tolerances::kExact;
    op.backward = tolerances::kExact;
    op.flops = [](const OpCase& s) { return 2.0 * elements(s); };
    op.bytes = [](const OpCase& s) { return 3 * kFloat * elements(s); };
    return op;
  }();
  return d;
}

const OpDescription& global_avg_pool_description() {
  static const OpDescription d = [] {
    OpDescription op;
    op.name = "global_avg_pool";
    op.cases = {{1, 1, 1, 1}, {1, 3, 5, 7}, {2, 5, 4, 4}, {3, 7, 13, 11}, {2, 65, 8, 8}};
    op.gradient_cases = {{2, 3, 3, 4}};
    op.benchmark_case = {64, 2048, 4, 4};
    op.flops = [](const OpCase& s) { return elements(s); };
    op.bytes = [](const OpCase& s) { return kFloat * (elements(s) + s.n * s.c); };
    return op;
  }();
  return d;
}

}  // namespace patchseg::nn
