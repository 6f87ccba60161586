#pragma once
// Stochastic gradient descent with momentum and L2 weight decay, on the device
// (kernels/nn/sgd.cl), in the PyTorch formulation:
//   v <- momentum * v + (grad + weight_decay * w)
//   w <- w - learning_rate * v
// with v starting at 0 for each parameter. Weight decay applies to every
// parameter it is given (biases and batch-norm scales included).

#include <map>
#include <vector>

#include "nn/layers/layer.hpp"

namespace patchseg::nn {

struct SgdOptions {
  float learning_rate = 1e-3f;  // the paper's initial rate
  float momentum = 0.9f;        // the paper is silent; the VGG paper's value
  float weight_decay = 5e-4f;   // the paper is silent; the VGG paper's value
};

class Sgd {
 public:
  Sgd(cl::DeviceContext& context, SgdOptions options = {});

  // One update of every parameter from its current gradient.
  void step(const std::vector<Parameter*>& parameters);
  void set_learning_rate(float rate) { options_.learning_rate = rate; }
  const SgdOptions& options() const { return options_; }
  // The velocity of a parameter (allocated on its first step).
  const Tensor& velocity(const Parameter& parameter) const;
  bool has_velocity(const Parameter& parameter) const { return velocity_.count(&parameter) != 0; }
  // Sets the velocity of a parameter (parameter.value.size() values), e.g.
  // when resuming from a checkpoint.
  void set_velocity(const Parameter& parameter, const std::vector<float>& values);

 private:
  cl::DeviceContext* context_;
  SgdOptions options_;
  std::map<const Parameter*, Tensor> velocity_;
  ::cl::Kernel step_;
};

}  // namespace patchseg::nn
