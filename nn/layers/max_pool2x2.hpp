#pragma once
// 2 x 2 max pooling with stride 2: x N x C x H x W -> y N x C x floor(H/2) x
// floor(W/2) (a trailing odd row or column is dropped, as in PyTorch).
// The forward pass records the flat input index of each window's first
// maximum (row-major window order); backward routes dy there, 0 elsewhere.

#include "nn/layers/layer.hpp"

namespace patchseg::nn {

class MaxPool2x2 final : public Layer {
 public:
  explicit MaxPool2x2(cl::DeviceContext& context);
  std::string name() const override { return "max_pool2x2"; }
  Shape output_shape(const Shape& input) const override { return {input.n, input.c, input.h / 2, input.w / 2}; }
  const Tensor& forward(const Tensor& input, Mode mode) override;
  const Tensor& backward(const Tensor& output_grad) override;
  // Flat input index of each output's maximum (N x C x H/2 x W/2), after forward.
  const cl::Buffer<int>& argmax() const { return argmax_; }

 private:
  cl::DeviceContext* context_;
  Shape input_shape_{0, 0, 0, 0};
  bool have_forward_ = false;
  Tensor output_, input_grad_;
  cl::Buffer<int> argmax_;
  ::cl::Kernel forward_, backward_;
};

}  // namespace patchseg::nn
