#pragma once
// Rectified linear unit, elementwise: y = max(x, 0), dx = dy * [x > 0].
// Any shape; output and gradients have the input's shape.

#include "nn/layers/layer.hpp"

namespace patchseg::nn {

class Relu final : public Layer {
 public:
  explicit Relu(cl::DeviceContext& context);
  std::string name() const override { return "relu"; }
  Shape output_shape(const Shape& input) const override { return input; }
  const Tensor& forward(const Tensor& input, Mode mode) override;
  const Tensor& backward(const Tensor& output_grad) override;

 private:
  cl::DeviceContext* context_;
  const Tensor* input_ = nullptr;
  Tensor output_, input_grad_;
  ::cl::Kernel forward_, backward_;
};

}  // namespace patchseg::nn
