#pragma once
// Reference k x k convolution (k odd, padding (k - 1) / 2, stride s, bias):
// naive loop nests, one loop per dimension, double accumulation. T is float
// (to compare with the device) or double (finite-difference gradient checks).
// x N x C x H x W, W K x C x k x k, b K, y N x K x Ho x Wo with
// Ho = (H - 1) / s + 1, Wo = (W - 1) / s + 1; all row-major.

#include <cstddef>
#include <vector>

namespace patchseg::nn::reference {

struct Conv2dShape {
  int n, c, h, w;  // input
  int k;           // output channels
  int kernel_size, stride;
  int out_h() const { return (h - 1) / stride + 1; }
  int out_w() const { return (w - 1) / stride + 1; }
  int pad() const { return (kernel_size - 1) / 2; }
  std::size_t x_index(int b, int ci, int i, int j) const {
    return ((static_cast<std::size_t>(b) * c + ci) * h + i) * w + j;
  }
  std::size_t y_index(int b, int o, int i, int j) const {
    return ((static_cast<std::size_t>(b) * k + o) * out_h() + i) * out_w() + j;
  }
  std::size_t w_index(int o, int ci, int dy, int dx) const {
    return ((static_cast<std::size_t>(o) * c + ci) * kernel_size + dy) * kernel_size + dx;
  }
};

template <typename T>
std::vector<T> conv2d_forward(const std::vector<T>& x, const Conv2dShape& s, const std::vector<T>& weight,
                              const std::vector<T>& bias) {
  std::vector<T> y(static_cast<std::size_t>(s.n) * s.k * s.out_h() * s.out_w());
  for (int b = 0; b < s.n; ++b)                // batch
    for (int o = 0; o < s.k; ++o)              // output channel
      for (int i = 0; i < s.out_h(); ++i)      // output row
        for (int j = 0; j < s.out_w(); ++j) {  // output column
          double sum = bias[o];
          for (int ci = 0; ci < s.c; ++ci)                  // input channel
            for (int dy = 0; dy < s.kernel_size; ++dy)      // kernel row
              for (int dx = 0; dx < s.kernel_size; ++dx) {  // kernel column
                const int si = i * s.stride + dy - s.pad(), sj = j * s.stride + dx - s.pad();
                if (si < 0 || si >= s.h || sj < 0 || sj >= s.w) continue;
                sum += static_cast<double>(weight[s.w_index(o, ci, dy, dx)]) * x[s.x_index(b, ci, si, sj)];
              }
          y[s.y_index(b, o, i, j)] = static_cast<T>(sum);
        }
  return y;
}

template <typename T>
struct Conv2dGrads {
  std::vector<T> input, weight, bias;
};

// Gradients of sum(dy * y) with respect to x, W and b: every product of the
// forward sum sends dy times its other factor to each factor.
template <typename T>
Conv2dGrads<T> conv2d_backward(const std::vector<T>& x, const Conv2dShape& s, const std::vector<T>& weight,
                               const std::vector<T>& dy) {
  std::vector<double> gx(x.size(), 0.0), gw(weight.size(), 0.0), gb(s.k, 0.0);
  for (int b = 0; b < s.n; ++b)                // batch
    for (int o = 0; o < s.k; ++o)              // output channel
      for (int i = 0; i < s.out_h(); ++i)      // output row
        for (int j = 0; j < s.out_w(); ++j) {  // output column
          const double g = dy[s.y_index(b, o, i, j)];
          gb[o] += g;
          for (int ci = 0; ci < s.c; ++ci)                  // input channel
            for (int ky = 0; ky < s.kernel_size; ++ky)      // kernel row
              for (int kx = 0; kx < s.kernel_size; ++kx) {  // kernel column
                const int si = i * s.stride + ky - s.pad(), sj = j * s.stride + kx - s.pad();
                if (si < 0 || si >= s.h || sj < 0 || sj >= s.w) continue;
                gx[s.x_index(b, ci, si, sj)] += g * weight[s.w_index(o, ci, ky, kx)];
                gw[s.w_index(o, ci, ky, kx)] += g * x[s.x_index(b, ci, si, sj)];
              }
        }
  return {std::vector<T>(gx.begin(), gx.end()), std::vector<T>(gw.begin(), gw.end()),
          std::vector<T>(gb.begin(), gb.end())};
}

}  // namespace patchseg::nn::reference
