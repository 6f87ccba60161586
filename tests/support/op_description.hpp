#pragma once
// One description per network op: its shapes (including edge sizes: 1,
// primes, counts that are not multiples of the work-group size), the range of
// its random inputs, its tolerances and its FLOP and byte counts. The
// correctness tests (tests/nn/) iterate over `cases`, and a benchmark can take
// the same description and report FLOP/s from `flops`.

#include <cstddef>
#include <string>
#include <vector>

namespace patchseg::nn {

// |got - want| <= abs + rel * |want|.
struct Tolerance {
  double abs = 0.0;
  double rel = 0.0;
  bool accepts(double got, double want) const;
};

// The tolerances of every op test, defined once.
namespace tolerances {
// Results computed with the same float operations in the same order.
inline constexpr Tolerance kExact{0.0, 0.0};
// Device float vs double reference, sums of at most a few thousand O(1) terms
// (GEMMs, reductions, normalisation).
inline constexpr Tolerance kDeviceFloat{2e-5, 2e-4};
// Winograd F(4x4, 3x3) in float (inference): its transform constants (up to 8
// and 1/24) make the rounding about 20 times F(2x2)'s (a float emulation, 30
// tiles of 31 channels of uniform [-1, 1] values: at most 8e-5 against 5e-6).
inline constexpr Tolerance kWinograd4x4{3e-4, 2e-4};
// Central finite differences in double on the reference vs its analytic
// backward (step kFiniteDifferenceStep).
inline constexpr Tolerance kFiniteDifference{1e-6, 1e-5};
inline constexpr double kFiniteDifferenceStep = 1e-5;
}  // namespace tolerances

// One shape of an op. Meaning per op: n batch, c input channels/features,
// h x w spatial size, k output channels/features (or classes).
struct OpCase {
  int n = 1, c = 1, h = 1, w = 1, k = 1;
  std::string str() const;
};

struct OpDescription {
  std::string name;
  std::vector<OpCase> cases;                      // test shapes, edge sizes first
  std::vector<OpCase> gradient_cases;             // smaller shapes for finite differences
  OpCase benchmark_case;                          // a VGG16-sized shape for benchmarks
  float input_min = -1.0f, input_max = 1.0f;      // uniform random inputs
  Tolerance forward = tolerances::kDeviceFloat;   // device vs reference
  Tolerance backward = tolerances::kDeviceFloat;  // device vs reference
  double (*flops)(const OpCase&) = nullptr;       // forward pass
  double (*bytes)(const OpCase&) = nullptr;       // forward pass, minimum traffic
};

const OpDescription& conv3x3_description();
const OpDescription& relu_description();
const OpDescription& max_pool2x2_description();
const OpDescription& linear_description();
const OpDescription& batch_norm2d_description();
const OpDescription& softmax_cross_entropy_description();
const OpDescription& dropout_description();
const OpDescription& sgd_description();
const OpDescription& adam_description();
const OpDescription& spectral_diffusion_description();
// ResNet50's layers: Conv2d as the 1 x 1 convolution (stride 1), the 1 x 1
// stride-2 projection and the stride-2 3 x 3 convolution, the residual add
// (k 1: with the ReLU) and global average pooling.
const OpDescription& conv1x1_description();
const OpDescription& conv1x1_stride2_description();
const OpDescription& conv3x3_stride2_description();
const OpDescription& residual_add_description();
const OpDescription& global_avg_pool_description();

}  // namespace patchseg::nn
