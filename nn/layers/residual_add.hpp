#pragma once
// The addition that joins a residual block's two paths, y = f(a + b) for
// a, b and y of one shape, f the ReLU that follows the sum in a ResNet block
// (`relu`) or the identity (which also sums the two paths' input gradients).
// d loss / d a = d loss / d b = dy where y > 0 (everywhere without the ReLU):
// backward returns that one tensor for both summands.

#include "nn/layers/layer.hpp"

namespace patchseg::nn {

class ResidualAdd {
 public:
  ResidualAdd(cl::DeviceContext& context, bool relu);

  bool relu() const { return relu_; }
  // Throws patchseg::Error when the shapes differ.
  const Tensor& forward(const Tensor& a, const Tensor& b);
  // From dy (the output's shape), right after forward: the gradient of either summand.
  const Tensor& backward(const Tensor& output_grad);

 private:
  cl::DeviceContext* context_;
  bool relu_;
  bool have_forward_ = false;
  Tensor output_, sum_grad_;
  ::cl::Kernel forward_, backward_;
};

}  // namespace patchseg::nn
