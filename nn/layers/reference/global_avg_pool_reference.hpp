#pragma once
// Reference global average pooling: x N x C x H x W -> y N x C, the mean of
// each plane; dx = dy / (H*W) over the plane.

#include <cstddef>
#include <vector>

namespace patchseg::nn::reference {

template <typename T>
std::vector<T> global_avg_pool_forward(const std::vector<T>& x, int n, int c, int h, int w) {
  const std::size_t plane = static_cast<std::size_t>(h) * w;
  std::vector<T> y(static_cast<std::size_t>(n) * c);
  for (std::size_t p = 0; p < y.size(); ++p) {  // (batch, channel) plane
    double sum = 0.0;
    for (std::size_t i = 0; i < plane; ++i) sum += x[p * plane + i];  // pixel
    y[p] = static_cast<T>(sum / static_cast<double>(plane));
  }
  return y;
}

template <typename T>
std::vector<T> global_avg_pool_backward(const std::vector<T>& dy, int h, int w) {
  const std::size_t plane = static_cast<std::size_t>(h) * w;
  std::vector<T> dx(dy.size() * plane);
  for (std::size_t p = 0; p < dy.size(); ++p)                                                   // plane
    for (std::size_t i = 0; i < plane; ++i) dx[p * plane + i] = dy[p] / static_cast<T>(plane);  // pixel
  return dx;
}

}  // namespace patchseg::nn::reference
