#pragma once
// Softmax cross-entropy with a weight per sample: logits N x K (K = C*H*W
// classes per sample), labels N in [0, K), weights N (>= 0; the caller
// normalizes them, e.g. vertex areas of a unit-area surface summing to 1):
//   loss = sum_n w_n (log sum_j exp(z[n][j] - m_n) - (z[n][label_n] - m_n))
// and d loss / d z = w_n (p - onehot(label)). With w_n = 1/N it is
// SoftmaxCrossEntropy; the softmax kernel is that layer's.

#include <vector>

#include "nn/tensor.hpp"

namespace patchseg::nn {

class WeightedSoftmaxCrossEntropy {
 public:
  explicit WeightedSoftmaxCrossEntropy(cl::DeviceContext& context);

  // The weighted loss. `weights` (N values) must stay alive until backward.
  // Throws patchseg::Error when the label or weight count differs from N or
  // a label is outside [0, K).
  float forward(const Tensor& logits, const std::vector<int>& labels, const Tensor& weights);
  const Tensor& backward();                                       // d loss / d logits, after forward
  const Tensor& probabilities() const { return probabilities_; }  // N x K x 1 x 1

 private:
  cl::DeviceContext* context_;
  Shape logits_shape_{0, 0, 0, 0};
  int classes_ = 0;
  const Tensor* weights_ = nullptr;
  cl::Buffer<int> labels_;
  Tensor probabilities_, row_loss_, loss_, logits_grad_;
  ::cl::Kernel forward_, sum_, backward_;
};

}  // namespace patchseg::nn
