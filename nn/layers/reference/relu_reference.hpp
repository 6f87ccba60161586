#pragma once
// Reference ReLU: y = max(x, 0), dx = dy * [x > 0], elementwise over any shape.

#include <vector>

namespace patchseg::nn::reference {

template <typename T>
std::vector<T> relu_forward(const std::vector<T>& x) {
  std::vector<T> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] > T(0) ? x[i] : T(0);  // element
  return y;
}

template <typename T>
std::vector<T> relu_backward(const std::vector<T>& x, const std::vector<T>& dy) {
  std::vector<T> dx(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) dx[i] = x[i] > T(0) ? dy[i] : T(0);  // element
  return dx;
}

}  // namespace patchseg::nn::reference
