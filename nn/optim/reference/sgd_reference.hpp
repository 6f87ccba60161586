#pragma once
// Reference SGD step with momentum and weight decay (see nn/optim/sgd.hpp),
// elementwise in double.

#include <vector>

namespace patchseg::nn::reference {

inline void sgd_step(std::vector<double>& w, const std::vector<double>& grad, std::vector<double>& velocity,
                     double learning_rate, double momentum, double weight_decay) {
  for (std::size_t i = 0; i < w.size(); ++i) {  // element
    velocity[i] = momentum * velocity[i] + (grad[i] + weight_decay * w[i]);
    w[i] -= learning_rate * velocity[i];
  }
}

}  // namespace patchseg::nn::reference
