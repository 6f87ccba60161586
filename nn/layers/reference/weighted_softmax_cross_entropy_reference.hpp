#pragma once
// Reference weighted softmax cross-entropy (see
// nn/layers/weighted_softmax_cross_entropy.hpp): each row by the unweighted
// reference, its loss and gradient scaled by the row's weight; double.

#include <vector>

#include "nn/layers/reference/softmax_cross_entropy_reference.hpp"

namespace patchseg::nn::reference {

template <typename T>
SoftmaxCrossEntropyResult<T> weighted_softmax_cross_entropy(const std::vector<T>& z, int rows, int classes,
                                                            const std::vector<int>& labels,
                                                            const std::vector<T>& weights) {
  SoftmaxCrossEntropyResult<T> r;
  for (int n = 0; n < rows; ++n) {  // sample
    const auto first = z.begin() + static_cast<std::ptrdiff_t>(n) * classes;
    const SoftmaxCrossEntropyResult<T> row =
        softmax_cross_entropy(std::vector<T>(first, first + classes), 1, classes, {labels[n]});
    r.loss += static_cast<double>(weights[n]) * row.loss;
    r.probabilities.insert(r.probabilities.end(), row.probabilities.begin(), row.probabilities.end());
    for (const T g : row.logits_grad) r.logits_grad.push_back(static_cast<T>(weights[n] * g));
  }
  return r;
}

}  // namespace patchseg::nn::reference
