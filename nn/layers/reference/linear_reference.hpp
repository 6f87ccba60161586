#pragma once
// Reference fully connected layer: y[n][o] = b[o] + sum_f W[o][f] x[n][f],
// x N x F, W O x F, b O, y N x O; double accumulation.

#include <vector>

namespace patchseg::nn::reference {

template <typename T>
std::vector<T> linear_forward(const std::vector<T>& x, int n, int f, const std::vector<T>& weight,
                              const std::vector<T>& bias, int o) {
  std::vector<T> y(static_cast<std::size_t>(n) * o);
  for (int b = 0; b < n; ++b)            // sample
    for (int out = 0; out < o; ++out) {  // output feature
      double sum = bias[out];
      for (int in = 0; in < f; ++in)  // input feature
        sum += static_cast<double>(weight[static_cast<std::size_t>(out) * f + in]) *
               x[static_cast<std::size_t>(b) * f + in];
      y[static_cast<std::size_t>(b) * o + out] = static_cast<T>(sum);
    }
  return y;
}

template <typename T>
struct LinearGrads {
  std::vector<T> input, weight, bias;
};

// Gradients of sum(dy * y).
template <typename T>
LinearGrads<T> linear_backward(const std::vector<T>& x, int n, int f, const std::vector<T>& weight, int o,
                               const std::vector<T>& dy) {
  LinearGrads<T> g;
  g.input.resize(x.size());
  g.weight.resize(weight.size());
  g.bias.resize(o);
  for (int b = 0; b < n; ++b)         // sample
    for (int in = 0; in < f; ++in) {  // input feature
      double sum = 0.0;
      for (int out = 0; out < o; ++out)  // output feature
        sum += static_cast<double>(dy[static_cast<std::size_t>(b) * o + out]) *
               weight[static_cast<std::size_t>(out) * f + in];
      g.input[static_cast<std::size_t>(b) * f + in] = static_cast<T>(sum);
    }
  for (int out = 0; out < o; ++out)   // output feature
    for (int in = 0; in < f; ++in) {  // input feature
      double sum = 0.0;
      for (int b = 0; b < n; ++b)  // sample
        sum += static_cast<double>(dy[static_cast<std::size_t>(b) * o + out]) * x[static_cast<std::size_t>(b) * f + in];
      g.weight[static_cast<std::size_t>(out) * f + in] = static_cast<T>(sum);
    }
  for (int out = 0; out < o; ++out) {  // output feature
    double sum = 0.0;
    for (int b = 0; b < n; ++b) sum += dy[static_cast<std::size_t>(b) * o + out];  // sample
    g.bias[out] = static_cast<T>(sum);
  }
  return g;
}

}  // namespace patchseg::nn::reference
