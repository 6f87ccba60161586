#pragma once
// 3 x 3 convolution, padding 1, stride 1, with bias (the VGG convolution):
//   y[n][k][i][j] = b[k] + sum_c sum_dy sum_dx W[k][c][dy][dx] x[n][c][i+dy-1][j+dx-1]
// x N x C x H x W -> y N x K x H x W; W K x C x 3 x 3, b K.
//
// The whole mini-batch is one GEMM: im2col builds col (C*9) x (N*H*W)
// (kernels/nn/im2col.cl), CLBlast computes W (K x C*9) * col, and a layout
// kernel adds the bias while reordering K x N x HW to N x K x HW. Backward:
// dW = dY' col^T and dcol = W^T dY' (two GEMMs over the batch), col2im
// gathers dx, and the bias gradient is a fixed-order row reduction of dY'.
// For inference, forward_eval_bn_relu() folds a following batch norm and ReLU
// into the layout kernel.

#include <cstdint>

#include "nn/layers/batch_norm2d.hpp"
#include "nn/layers/layer.hpp"

namespace patchseg::nn {

class Conv3x3 final : public Layer {
 public:
  // Weights He-normal from `seed` (fan-in C*9), bias 0.
  Conv3x3(cl::DeviceContext& context, int in_channels, int out_channels, std::uint64_t seed = 1);

  std::string name() const override { return "conv3x3"; }
  Shape output_shape(const Shape& input) const override;
  const Tensor& forward(const Tensor& input, Mode mode) override;
  const Tensor& backward(const Tensor& output_grad) override;
  std::vector<Parameter*> parameters() override { return {&weight_, &bias_}; }

  // relu(bn(conv(x))) in evaluation mode, the batch norm (with its running
  // statistics; nullptr for none) and the ReLU applied as the GEMM output is
  // reordered: two passes over the activations fewer. No backward follows.
  const Tensor& forward_eval_bn_relu(const Tensor& input, BatchNorm2d* bn);

  int in_channels() const { return in_channels_; }
  // Whether backward() computes d loss / d input (default true). The first
  // layer of a network has nothing upstream to train, and skipping its input
  // gradient saves the largest GEMM and col2im of the backward pass;
  // backward() then returns an empty tensor.
  void set_input_gradient(bool enabled) { input_gradient_ = enabled; }
  int out_channels() const { return out_channels_; }
  Parameter& weight() { return weight_; }  // K x C x 3 x 3
  Parameter& bias() { return bias_; }      // K x 1 x 1 x 1

 private:
  // im2col and the GEMM of the forward pass: knp_ = W * col(input), K x (N*H*W).
  void convolve(const Tensor& input);

  cl::DeviceContext* context_;
  int in_channels_, out_channels_;
  bool input_gradient_ = true;
  Parameter weight_, bias_;
  const Tensor* input_ = nullptr;
  Tensor output_, input_grad_;
  cl::Buffer<float> col_;  // (C*9) x (N*H*W); dcol in backward
  cl::Buffer<float> knp_;  // K x (N*H*W): GEMM output, then dY'
  Tensor scale_, offset_;   // K: the folded affine map of forward_eval_bn_relu
  ::cl::Kernel im2col_, col2im_, to_nkp_bias_, to_knp_, row_sums_, eval_affine_, to_nkp_affine_relu_;
};

}  // namespace patchseg::nn
