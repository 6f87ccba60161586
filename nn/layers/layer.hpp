#pragma once
// The interface of every network layer.
//
// forward(x) computes and keeps the output; x must stay alive and unchanged
// until backward. backward(dy) takes d loss / d output (the output's shape),
// overwrites the gradients of the layer's parameters (no accumulation across
// calls) and returns d loss / d input. A backward pass needs the forward pass
// of the same input just before it, since layers reuse forward workspaces.

#include <string>
#include <vector>

#include "nn/tensor.hpp"

namespace patchseg::nn {

enum class Mode {
  kTrain,  // batch statistics (batch normalization), dropout active
  kEval,   // running statistics, deterministic inference
};

// A trainable tensor and its gradient (same shape).
struct Parameter {
  std::string name;  // "weight", "bias", "gamma", "beta"
  Tensor value;
  Tensor grad;
};

class Layer {
 public:
  virtual ~Layer() = default;
  virtual std::string name() const = 0;
  virtual Shape output_shape(const Shape& input) const = 0;
  virtual const Tensor& forward(const Tensor& input, Mode mode) = 0;
  virtual const Tensor& backward(const Tensor& output_grad) = 0;
  virtual std::vector<Parameter*> parameters() { return {}; }
};

}  // namespace patchseg::nn
