#pragma once
// Fully connected layer: each sample's C*H*W inputs, flattened in NCHW order,
// map to `out_features` outputs:
//   y[n][o] = b[o] + sum_f W[o][f] x[n][f]
// x N x C x H x W (F = C*H*W) -> y N x O x 1 x 1; W O x F, b O.
// Forward y = x W^T, backward dx = dy W and dW = dy^T x are CLBlast GEMMs
// over the batch; db is a per-column sum of dy in batch order.

#include <cstdint>

#include "nn/layers/layer.hpp"

namespace patchseg::nn {

class Linear final : public Layer {
 public:
  // Weights He-normal from `seed` (fan-in F), bias 0.
  Linear(cl::DeviceContext& context, int in_features, int out_features, std::uint64_t seed = 1);

  std::string name() const override { return "linear"; }
  Shape output_shape(const Shape& input) const override;
  const Tensor& forward(const Tensor& input, Mode mode) override;
  const Tensor& backward(const Tensor& output_grad) override;
  std::vector<Parameter*> parameters() override { return {&weight_, &bias_}; }

  int in_features() const { return in_features_; }
  int out_features() const { return out_features_; }
  Parameter& weight() { return weight_; }  // O x F x 1 x 1
  Parameter& bias() { return bias_; }      // O x 1 x 1 x 1

 private:
  cl::DeviceContext* context_;
  int in_features_, out_features_;
  Parameter weight_, bias_;
  const Tensor* input_ = nullptr;
  Tensor output_, input_grad_;
  ::cl::Kernel bias_add_, column_sums_;
};

}  // namespace patchseg::nn
