#pragma once
// Reference softmax cross-entropy over rows x classes logits, mean over rows,
// row maximum subtracted; double accumulation.

#include <algorithm>
#include <cmath>
#include <vector>

namespace patchseg::nn::reference {

template <typename T>
struct SoftmaxCrossEntropyResult {
  double loss = 0.0;
  std::vector<T> probabilities;  // rows x classes
  std::vector<T> logits_grad;    // d loss / d logits, rows x classes
};

template <typename T>
SoftmaxCrossEntropyResult<T> softmax_cross_entropy(const std::vector<T>& z, int rows, int classes,
                                                   const std::vector<int>& labels) {
  SoftmaxCrossEntropyResult<T> r;
  r.probabilities.resize(z.size());
  r.logits_grad.resize(z.size());
  double total = 0.0;
  for (int n = 0; n < rows; ++n) {  // sample
    const std::size_t row = static_cast<std::size_t>(n) * classes;
    double m = z[row];
    for (int k = 1; k < classes; ++k) m = std::max(m, static_cast<double>(z[row + k]));  // class
    double sum = 0.0;
    for (int k = 0; k < classes; ++k) sum += std::exp(static_cast<double>(z[row + k]) - m);  // class
    total += std::log(sum) - (static_cast<double>(z[row + labels[n]]) - m);
    for (int k = 0; k < classes; ++k) {  // class
      const double p = std::exp(static_cast<double>(z[row + k]) - m) / sum;
      r.probabilities[row + k] = static_cast<T>(p);
      r.logits_grad[row + k] = static_cast<T>((p - (k == labels[n] ? 1.0 : 0.0)) / rows);
    }
  }
  r.loss = total / rows;
  return r;
}

}  // namespace patchseg::nn::reference
