#pragma once
// 3 x 3 convolution, padding 1, stride 1, with bias (the VGG convolution):
//   y[n][k][i][j] = b[k] + sum_c sum_dy sum_dx W[k][c][dy][dx] x[n][c][i+dy-1][j+dx-1]
// x N x C x H x W -> y N x K x H x W; W K x C x 3 x 3, b K.
//
// Three algorithms over the whole mini-batch, two of them turning it into
// GEMMs (nn/gemm.hpp):
//
// im2col: col (C*9) x (N*H*W) (kernels/nn/im2col.cl), one GEMM W (K x C*9) *
// col, and a layout kernel that adds the bias while reordering K x N x HW to
// N x K x HW. Backward: dW = dY' col^T and dcol = W^T dY', col2im gathers dx,
// and the bias gradient is a fixed-order row reduction of dY'.
//
// Winograd F(2x2, 3x3) (kernels/nn/winograd.cl), for even H and W: the
// weights and the 4 x 4 input tiles are transformed, 16 GEMMs K x C by
// C x (N*H*W/4) multiply them, and the output transform writes N x K x H x W
// with the bias: 2.25 times fewer multiply-adds and a lowered input of 4 C N H W
// values instead of 9. Backward runs the transposes of the same steps.
// Inference (forward_eval_bn_relu, which no backward follows) can run
// F(4x4, 3x3) where H and W are multiples of 4 (kernels/nn/winograd4.cl):
// 6 x 6 input tiles, 36 GEMMs K x C by C x (N*H*W/16), 4 times fewer
// multiply-adds than im2col and a lowered input of 2.25 C N H W values.
//
// Direct (kernels/nn/direct_conv.cl): no lowering and no GEMM, 16 output
// channels at 8 pixels per work-item in vector registers; the CPU devices'
// default for layers of up to 64 x 64 channels, where it beats both GEMM
// forms. Its backward computes dx with the same kernel (the adjoint is a
// convolution of dY with mirrored taps) and dW, db as tap sums of dY against
// the zero-bordered input per chunk of images, the chunks added in order.
//
// For inference, forward_eval_bn_relu() folds a following batch norm and ReLU
// into the kernel that writes the output.

#include <cstdint>
#include <string>

#include "nn/layers/batch_norm2d.hpp"
#include "nn/layers/conv_flops.hpp"
#include "nn/layers/layer.hpp"

namespace patchseg::nn {

enum class ConvAlgorithm {
  // The default: kDirect on the CPU path (nn/device_path.hpp) up to 64 x 64 channels, else
  // Winograd, in inference F(4x4) only on the layers where it beats F(2x2).
  kAuto,
  kIm2col,  // im2col everywhere
  // Winograd where H and W are even (it needs them even), im2col elsewhere;
  // in inference F(4x4) wherever H and W are multiples of 4.
  kWinograd,
  kWinograd2x2,  // kWinograd with F(2x2) in inference too
  kDirect,       // direct everywhere
};

// "auto", "im2col", "winograd", "winograd2x2" or "direct"; throws patchseg::Error on another name.
ConvAlgorithm parse_conv_algorithm(const std::string& name);
const char* conv_algorithm_name(ConvAlgorithm algorithm);  // the inverse
// The process-wide choice: the last set_conv_algorithm, else kAuto. The entry
// points set it from PATCHSEG_CONV (tools/runtime_settings.hpp).
ConvAlgorithm conv_algorithm();
void set_conv_algorithm(ConvAlgorithm algorithm);

// Register blocking of the direct kernels (kernels/nn/direct_conv.cl).
struct DirectKernelShape {
  int row_channels = 16;    // output channels a work-item of the rows kernel holds, 1 to 16
  int gradient_lanes = 16;  // output channels per weight-gradient vector, 8 or 16
};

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
  // The algorithm of the last forward pass (its backward runs the same;
  // kDirect before any).
  ConvKernel last_kernel() const { return kernel_; }
  // Whether backward() computes d loss / d input (default true). The first
  // layer of a network has nothing upstream to train, and skipping its input
  // gradient saves the largest GEMM and col2im of the backward pass;
  // backward() then returns an empty tensor.
  void set_input_gradient(bool enabled) { input_gradient_ = enabled; }
  bool input_gradient() const { return input_gradient_; }
  // The direct kernels' register blocking (throws patchseg::Error outside
  // the ranges of DirectKernelShape). The constructor sets it from the
  // device's native float vector width; other values are for tests.
  void set_direct_kernel_shape(const DirectKernelShape& shape);
  int out_channels() const { return out_channels_; }
  Parameter& weight() { return weight_; }  // K x C x 3 x 3
  Parameter& bias() { return bias_; }      // K x 1 x 1 x 1

 private:
  // scale_, offset_ = the affine map after the convolution: the bias alone
  // (bn nullptr) or the bias and an evaluation-mode batch norm.
  void set_affine(BatchNorm2d* bn);
  // The forward pass: output_ = f(scale_ * conv + offset_), f the ReLU if
  // `relu`, directly or by lowering the input into lowered_ and multiplying
  // (into product_); `inference` where no backward follows (which allows
  // Winograd F(4x4)).
  void convolve(const Tensor& input, bool relu, bool inference);
  // Winograd with output tiles of `tile` x `tile` (2 or 4) of `input` into
  // output_: the weights transformed, lowered_ the input tiles, product_ their
  // products.
  void winograd_forward(const Tensor& input, int tile, int relu_flag);
  // The direct kernel on `input` (N x C x H x W, or dY for `adjoint`, the
  // input gradient): output = f(scale * conv + offset) per output channel.
  void run_direct(const Tensor& input, bool adjoint, const Tensor& scale, const Tensor& offset, int relu_flag,
                  Tensor& output);
  void backward_im2col(const Tensor& output_grad, const Shape& s);
  void backward_winograd(const Tensor& output_grad, const Shape& s);
  // dW and db by the direct kernels (no lowering), then dx by the adjoint.
  void backward_direct(const Tensor& output_grad, const Shape& s);
  static constexpr int kDirectBlock = 16;    // output channels a work-item holds (a float16)
  static int padded_channels(int channels);  // rounded up to kDirectBlock
  void sum_bias_gradient(int offset, int columns);

  cl::DeviceContext* context_;
  int in_channels_, out_channels_;
  bool input_gradient_ = true;
  ConvKernel kernel_ = ConvKernel::kDirect;  // of the last forward, which its backward follows
  DirectKernelShape direct_shape_;
  Parameter weight_, bias_;
  const Tensor* input_ = nullptr;
  Tensor output_, input_grad_;
  // The lowered input: im2col's (C*9) x (N*H*W) or Winograd's 16 x C x (N*H*W/4)
  // tiles (36 x C x (N*H*W/16) for F(4x4)); their gradients in backward.
  cl::Buffer<float> lowered_;
  // The GEMM output: K x (N*H*W) or 16 x K x (N*H*W/4) (36 x K x (N*H*W/16) for
  // F(4x4)); then dY' or dM in backward.
  cl::Buffer<float> product_;
  cl::Buffer<float> winograd_weight_, winograd_weight_grad_;  // 16 x K x C
  cl::Buffer<float> winograd4x4_weight_;                      // 36 x K x C, allocated at first use
  // The direct kernel's zero-bordered input (x, or dY for the input gradient)
  // and weights (kernels/nn/direct_conv.cl).
  cl::Buffer<float> padded_, direct_weight_;
  Tensor unit_scale_, zero_offset_;  // C ones and zeros: the input gradient's affine map
  // Backward of a direct layer: dY pixel-major (N*H*W x Kp) and the per-image
  // sums of the weight (N x C x 9 x Kp) and bias (N x Kp) gradients.
  cl::Buffer<float> output_grad_by_pixel_, weight_partials_, bias_partials_;
  int weight_slice_ = 0;   // elements between their slices
  Tensor scale_, offset_;  // K
  ::cl::Kernel im2col_, col2im_, to_knp_, row_sums_, eval_affine_, to_nkp_affine_;
  ::cl::Kernel wino_weight_, wino_weight_grad_, wino_input_, wino_tile_grad_, wino_input_grad_, wino_output_,
      wino_output_grad_;
  ::cl::Kernel wino4_weight_, wino4_input_, wino4_output_;
  ::cl::Kernel direct_pad_, direct_weight_layout_, direct_forward_, direct_forward_rows_, direct_grad_layout_,
      direct_weight_partials_, direct_weight_grad_;
};

}  // namespace patchseg::nn
