#include "nn/layers/conv_flops.hpp"

#include "host/core/error.hpp"
#include "nn/layers/conv3x3.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

// The hand counts below take N = 1, C = 2, K = 3 and follow each kernel's
// lines (kernels/nn/winograd.cl, winograd4.cl, direct_conv.cl, conv2d.cl)
// term by term, independently of conv_flops.cpp's closed forms.

TEST_CASE("conv flops: Winograd F(2x2) on a 4 x 4 image matches a hand count", "[nn][conv_flops]") {
  const ConvShape shape{1, 2, 3, 4, 4};
  // 2 x 2 tiles (T = 4). Weight transform 42 per (k, c): 6 pairs, 252.
  // Input transform: 2 channels x 2 tile rows, each 4 + 2 tiles x 24: 208.
  // 16 GEMMs 3 x 4 by 2: 16 x 2 x 3 x 4 x 2 = 768. Output transform 32 per
  // (k, tile): 12 x 32 = 384.
  const double forward = 252 + 208 + 768 + 384;
  // Output gradient 12 x 12 = 144, bias sums 12, dU GEMMs 768, weight
  // gradient 56 x 6 = 336.
  const double weights_only = 144 + 12 + 768 + 336;
  // dV GEMMs 768, tile gradient 32 per (c, tile): 256, and the sums into
  // dx: pixel rows 0..3 lie in 1, 2, 2, 1 tile rows, so 6 x 6 tiles per
  // channel add into its pixels, 72 for both.
  const double with_dx = weights_only + 768 + 256 + 72;
  const ConvFlops f = executed_conv_flops(ConvKernel::kWinograd2x2, shape, true);
  CHECK(f.forward == forward);
  CHECK(f.backward == with_dx);
  CHECK(executed_conv_flops(ConvKernel::kWinograd2x2, shape, false).backward == weights_only);
  // The definition: 2 x 3 x 2 x 9 x 16 = 1728, 2.25 times the 768 of the GEMMs.
  CHECK(direct_conv_flops(shape) == 1728);
}

TEST_CASE("conv flops: Winograd F(4x4) on an 8 x 8 image matches a hand count", "[nn][conv_flops]") {
  const ConvShape shape{1, 2, 3, 8, 8};
  // T = 4 tiles. Weights 9 columns of G at 17 each per (k, c): 6 x 153 = 918.
  // Input: 2 channels x 2 tile rows, each (1 + 2 x 10) columns of B^T at 24:
  // 2016. 36 GEMMs 3 x 4 by 2: 1728. Output 10 columns of A^T at 13 and 16
  // affine maps at 2 per (k, tile): 12 x 162 = 1944.
  const ConvFlops f = executed_conv_flops(ConvKernel::kWinograd4x4, shape, false);
  CHECK(f.forward == 918 + 2016 + 1728 + 1944);
  CHECK(f.backward == 0);
  // 4 times fewer products than the definition's 2 x 3 x 2 x 9 x 64.
  CHECK(direct_conv_flops(shape) == 4 * 1728);
}

TEST_CASE("conv flops: direct and im2col count the definition and what surrounds it", "[nn][conv_flops]") {
  const ConvShape unit{1, 2, 3, 4, 4};
  // Direct: 1728 taps and the affine map of 3 x 16 outputs (96); backward
  // dW's 1728 and db's 48 sums, dx's 1728 and its affine map of 2 x 16 (64).
  const ConvFlops direct = executed_conv_flops(ConvKernel::kDirect, unit, true);
  CHECK(direct.forward == 1728 + 96);
  CHECK(direct.backward == 1728 + 48 + 1728 + 64);
  // im2col, 3 x 3 stride 2 on 5 x 5 (3 x 3 outputs): the GEMM 2 x 3 x 18 x 9
  // = 972 and the affine map (54); backward db 27, dW 972, dcol 972, and
  // col2im: along each side, taps -1, 0, +1 of outputs 0..2 land inside at
  // 2, 3, 2 outputs, so 7 x 7 values per channel add into dx: 98.
  const ConvShape strided{1, 2, 3, 5, 5, 3, 2};
  CHECK(direct_conv_flops(strided) == 972);
  const ConvFlops im2col = executed_conv_flops(ConvKernel::kIm2col, strided, true);
  CHECK(im2col.forward == 972 + 54);
  CHECK(im2col.backward == 27 + 972 + 972 + 98);
  CHECK(executed_conv_flops(ConvKernel::kIm2col, strided, false).backward == 27 + 972);
}

TEST_CASE("conv flops: shapes an algorithm cannot run are refused", "[nn][conv_flops]") {
  CHECK_THROWS_AS(executed_conv_flops(ConvKernel::kWinograd2x2, ConvShape{1, 2, 3, 5, 4}, true), patchseg::Error);
  CHECK_THROWS_AS(executed_conv_flops(ConvKernel::kWinograd4x4, ConvShape{1, 2, 3, 6, 8}, false), patchseg::Error);
  CHECK_THROWS_AS(executed_conv_flops(ConvKernel::kDirect, ConvShape{1, 2, 3, 4, 4, 1, 1}, true), patchseg::Error);
}

TEST_CASE("conv flops: a 3x3 convolution reports the algorithm it ran", "[nn][conv_flops]") {
  Conv3x3 conv(device(), 2, 3, 11);
  const Tensor x(device(), Shape{1, 2, 8, 8}, random_values(128, -1.0f, 1.0f, 12));
  const auto ran = [&](ConvAlgorithm algorithm, bool inference) {
    const ScopedConvAlgorithm scoped(algorithm);
    if (inference) {
      conv.forward_eval_bn_relu(x, nullptr);
    } else {
      conv.forward(x, Mode::kTrain);
    }
    return conv.last_kernel();
  };
  CHECK(ran(ConvAlgorithm::kDirect, false) == ConvKernel::kDirect);
  CHECK(ran(ConvAlgorithm::kIm2col, false) == ConvKernel::kIm2col);
  CHECK(ran(ConvAlgorithm::kWinograd, false) == ConvKernel::kWinograd2x2);
  CHECK(ran(ConvAlgorithm::kWinograd, true) == ConvKernel::kWinograd4x4);
  CHECK(ran(ConvAlgorithm::kWinograd2x2, true) == ConvKernel::kWinograd2x2);
  CHECK(std::string(conv_kernel_name(ConvKernel::kWinograd4x4)) == "winograd_f4x4");
}
