#pragma once
// k x k convolution (k odd) with padding (k - 1) / 2, a stride and a bias:
//   y[n][o][i][j] = b[o] + sum_c sum_dy sum_dx W[o][c][dy][dx] x[n][c][i*s+dy-p][j*s+dx-p]
// x N x C x H x W -> y N x K x Ho x Wo with Ho = (H - 1) / s + 1, Wo alike
// (ceil(H / s)); W K x C x k x k, b K. ResNet50's 1 x 1 convolutions (stride
// 1, and 2 in the projection shortcuts) and its stride-2 3 x 3 convolutions;
// a 3 x 3 stride-1 convolution is Conv3x3, with its faster algorithms.
//
// By im2col over the whole mini-batch (kernels/nn/conv2d.cl): col
// (C*k*k) x (N*Ho*Wo), one GEMM W (K x C*k*k) * col (nn/gemm.hpp), and the
// layout kernel that adds the bias while reordering K x N x P to N x K x P
// (kernels/nn/conv_layout.cl). Backward: dW = dY' col^T, dcol = W^T dY',
// col2im gathers dx, and the bias gradient is a fixed-order row reduction of
// dY' (kernels/nn/bias.cl), as Conv3x3's im2col path.

#include <cstdint>

#include "nn/layers/layer.hpp"

namespace patchseg::nn {

struct Conv2dGeometry {
  int kernel_size = 1;  // k, odd
  int stride = 1;       // s >= 1
};

class Conv2d final : public Layer {
 public:
  // Weights He-normal from `seed` (fan-in C*k*k), bias 0. Throws
  // patchseg::Error on non-positive channels, an even kernel or a stride < 1.
  Conv2d(cl::DeviceContext& context, int in_channels, int out_channels, Conv2dGeometry geometry,
         std::uint64_t seed = 1);

  std::string name() const override { return "conv2d"; }
  Shape output_shape(const Shape& input) const override;
  const Tensor& forward(const Tensor& input, Mode mode) override;
  const Tensor& backward(const Tensor& output_grad) override;
  std::vector<Parameter*> parameters() override { return {&weight_, &bias_}; }

  const Conv2dGeometry& geometry() const { return geometry_; }
  int in_channels() const { return in_channels_; }
  int out_channels() const { return out_channels_; }
  // Whether backward() computes d loss / d input (default true); without it
  // the dcol GEMM and col2im are skipped and backward() returns an empty tensor.
  void set_input_gradient(bool enabled) { input_gradient_ = enabled; }
  bool input_gradient() const { return input_gradient_; }
  Parameter& weight() { return weight_; }  // K x C x k x k
  Parameter& bias() { return bias_; }      // K x 1 x 1 x 1

 private:
  cl::DeviceContext* context_;
  int in_channels_, out_channels_;
  Conv2dGeometry geometry_;
  bool input_gradient_ = true;
  Parameter weight_, bias_;
  const Tensor* input_ = nullptr;
  Tensor output_, input_grad_;
  Tensor unit_scale_;          // K ones: the bias is the layout kernel's offset
  cl::Buffer<float> lowered_;  // col, then dcol in backward
  cl::Buffer<float> product_;  // W col (K x N*Ho*Wo), then dY' in backward
  ::cl::Kernel im2col_, col2im_, to_knp_, to_nkp_affine_, row_sums_;
};

}  // namespace patchseg::nn
