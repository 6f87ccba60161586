#pragma once
// Reference residual addition: y = f(a + b), f the ReLU or the identity, and
// the gradient of either summand, dy * [y > 0] (dy without the ReLU);
// elementwise over any shape.

#include <vector>

namespace patchseg::nn::reference {

template <typename T>
std::vector<T> residual_add_forward(const std::vector<T>& a, const std::vector<T>& b, bool relu) {
  std::vector<T> y(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {  // element
    const T sum = a[i] + b[i];
    y[i] = relu && !(sum > T(0)) ? T(0) : sum;
  }
  return y;
}

template <typename T>
std::vector<T> residual_add_backward(const std::vector<T>& y, const std::vector<T>& dy, bool relu) {
  std::vector<T> g(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) g[i] = relu && !(y[i] > T(0)) ? T(0) : dy[i];  // element
  return g;
}

}  // namespace patchseg::nn::reference
