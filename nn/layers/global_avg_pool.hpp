#pragma once
// Global average pooling: x N x C x H x W -> y N x C x 1 x 1, each output the
// mean of its channel's H x W plane; dx = dy / (H*W) over the plane. The
// pooling before a ResNet's classifier head.

#include "nn/layers/layer.hpp"

namespace patchseg::nn {

class GlobalAvgPool final : public Layer {
 public:
  explicit GlobalAvgPool(cl::DeviceContext& context);
  std::string name() const override { return "global_avg_pool"; }
  Shape output_shape(const Shape& input) const override { return {input.n, input.c, 1, 1}; }
  const Tensor& forward(const Tensor& input, Mode mode) override;
  const Tensor& backward(const Tensor& output_grad) override;

 private:
  cl::DeviceContext* context_;
  Shape input_shape_{0, 0, 0, 0};
  bool have_forward_ = false;
  Tensor output_, input_grad_;
  ::cl::Kernel forward_, backward_;
};

}  // namespace patchseg::nn
