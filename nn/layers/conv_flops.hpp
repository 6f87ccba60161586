#pragma once
// The arithmetic a convolution layer executes, per algorithm, beside the
// count of the convolution's definition. Benchmarks divide the first by the
// time for the rate the machine really ran at (comparable with its FMA
// peak) and the second for the "effective" rate, which Winograd's fewer
// multiplications lift past the peak.
//
// Counts are floating-point operations as the kernels write them: one per
// add, subtract or multiply (a multiply-add two, a negation or a ReLU none),
// over the GEMMs (gemm_flops) and the kernels around them: Winograd's
// transforms, the col2im and tile-gradient sums, bias-gradient sums and the
// affine map (scale * y + offset) every forward pass applies to its output.
// Data movement (im2col, padding, layouts) adds nothing. The derivation of
// each term is in conv_flops.cpp, beside the kernels it reads.

namespace patchseg::nn {

// The algorithm a convolution ran (Conv3x3::last_kernel; Conv2d is always
// im2col), nn/layers/conv3x3.hpp describes each.
enum class ConvKernel {
  kDirect,
  kIm2col,       // im2col + one GEMM
  kWinograd2x2,  // F(2x2, 3x3): 16 GEMMs over 4 x 4 tiles
  kWinograd4x4,  // F(4x4, 3x3), inference only: 36 GEMMs over 6 x 6 tiles
};
// "direct", "im2col", "winograd_f2x2" or "winograd_f4x4".
const char* conv_kernel_name(ConvKernel kernel);

// A convolution's geometry: N x C x H x W in, N x K x Ho x Wo out,
// Ho = (H - 1) / stride + 1 (Wo alike), k x k taps, padding (k - 1) / 2.
struct ConvShape {
  int batch = 1;         // N
  int in_channels = 1;   // C
  int out_channels = 1;  // K
  int height = 1;        // H of the input
  int width = 1;         // W of the input
  int kernel_size = 3;   // k, odd
  int stride = 1;        // s >= 1
};

// Operations of one pass of a layer.
struct ConvFlops {
  double forward = 0.0;
  double backward = 0.0;  // dW, db and (where asked for) dx; 0 for F(4x4), which runs no backward
};

// 2 K C k^2 Ho Wo N: the multiply-adds of the definition, whichever
// algorithm runs (the effective count).
double direct_conv_flops(const ConvShape& shape);

// What `kernel` executes on `shape`, its backward with or without the input
// gradient dx. Throws patchseg::Error where `kernel` cannot run `shape`
// (direct and Winograd: 3 x 3 stride 1 only; Winograd F(2x2) needs H and W
// even, F(4x4) multiples of 4).
ConvFlops executed_conv_flops(ConvKernel kernel, const ConvShape& shape, bool input_gradient);

}  // namespace patchseg::nn
