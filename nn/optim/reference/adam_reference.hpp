#pragma once
// Reference Adam step (see nn/optim/adam.hpp), the textbook form with
// bias-corrected moments, elementwise in double; `step` is 1 on the first.

#include <cmath>
#include <cstdint>
#include <vector>

namespace patchseg::nn::reference {

inline void adam_step(std::vector<double>& w, const std::vector<double>& grad, std::vector<double>& mean,
                      std::vector<double>& square, std::uint64_t step, double learning_rate, double beta1, double beta2,
                      double epsilon) {
  const double t = static_cast<double>(step);
  for (std::size_t i = 0; i < w.size(); ++i) {  // element
    mean[i] = beta1 * mean[i] + (1 - beta1) * grad[i];
    square[i] = beta2 * square[i] + (1 - beta2) * grad[i] * grad[i];
    const double mean_hat = mean[i] / (1 - std::pow(beta1, t));
    const double square_hat = square[i] / (1 - std::pow(beta2, t));
    w[i] -= learning_rate * mean_hat / (std::sqrt(square_hat) + epsilon);
  }
}

}  // namespace patchseg::nn::reference
