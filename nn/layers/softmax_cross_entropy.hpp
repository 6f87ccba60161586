#pragma once
// Softmax with cross-entropy, the training loss: logits N x K (any N x C x H x W
// with K = C*H*W classes per sample), labels N integers in [0, K):
//   p[n][k] = exp(z[n][k] - m_n) / sum_j exp(z[n][j] - m_n),  m_n = max_j z[n][j]
//   loss = (1/N) sum_n (log sum_j exp(z[n][j] - m_n) - (z[n][label_n] - m_n))
// and d loss / d z = (p - onehot(label)) / N. Subtracting the row maximum keeps
// every exponential in (0, 1]: no overflow for any finite logits.

#include <string>
#include <vector>

#include "nn/tensor.hpp"

namespace patchseg::nn {

class SoftmaxCrossEntropy {
 public:
  explicit SoftmaxCrossEntropy(cl::DeviceContext& context);

  // The mean loss over the batch. Throws patchseg::Error when the label count
  // differs from N or a label is outside [0, K).
  float forward(const Tensor& logits, const std::vector<int>& labels);
  // d loss / d logits (the logits' shape), after forward. With mean_rows > 0
  // the gradient is that of the sum of the row losses over mean_rows (the rows
  // of a batch split over data-parallel ranks) instead of their mean.
  const Tensor& backward(int mean_rows = 0);
  // Softmax probabilities (N x K x 1 x 1) of the last forward.
  const Tensor& probabilities() const { return probabilities_; }

 private:
  cl::DeviceContext* context_;
  Shape logits_shape_{0, 0, 0, 0};
  int classes_ = 0;
  cl::Buffer<int> labels_;
  Tensor probabilities_, row_loss_, loss_, logits_grad_;
  ::cl::Kernel forward_, mean_, backward_;
};

// Throws patchseg::Error naming the loss (`loss_name`) and the sample of the
// first label outside [0, classes).
void check_class_labels(const std::vector<int>& labels, int classes, const std::string& loss_name);

}  // namespace patchseg::nn
