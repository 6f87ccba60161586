#pragma once
// Reference 3 x 3 convolution (padding 1, stride 1, bias): naive loop nests,
// one loop per dimension, double accumulation. T is float (to compare with
// the device) or double (finite-difference gradient checks).
// x N x C x H x W, W K x C x 3 x 3, b K, y N x K x H x W; all row-major.

#include <vector>

namespace patchseg::nn::reference {

template <typename T>
std::vector<T> conv3x3_forward(const std::vector<T>& x, int n, int c, int h, int w, const std::vector<T>& weight,
                               const std::vector<T>& bias, int k) {
  std::vector<T> y(static_cast<std::size_t>(n) * k * h * w);
  for (int b = 0; b < n; ++b)          // batch
    for (int o = 0; o < k; ++o)        // output channel
      for (int i = 0; i < h; ++i)      // output row
        for (int j = 0; j < w; ++j) {  // output column
          double sum = bias[o];
          for (int ci = 0; ci < c; ++ci)        // input channel
            for (int dy = 0; dy < 3; ++dy)      // kernel row
              for (int dx = 0; dx < 3; ++dx) {  // kernel column
                const int si = i + dy - 1, sj = j + dx - 1;
                if (si < 0 || si >= h || sj < 0 || sj >= w) continue;
                sum += static_cast<double>(weight[((o * c + ci) * 3 + dy) * 3 + dx]) *
                       x[((static_cast<std::size_t>(b) * c + ci) * h + si) * w + sj];
              }
          y[((static_cast<std::size_t>(b) * k + o) * h + i) * w + j] = static_cast<T>(sum);
        }
  return y;
}

template <typename T>
struct Conv3x3Grads {
  std::vector<T> input, weight, bias;
};

// Gradients of sum(dy * y) with respect to x, W and b.
template <typename T>
Conv3x3Grads<T> conv3x3_backward(const std::vector<T>& x, int n, int c, int h, int w, const std::vector<T>& weight,
                                 int k, const std::vector<T>& dy) {
  Conv3x3Grads<T> g;
  g.input.assign(x.size(), T(0));
  g.weight.assign(weight.size(), T(0));
  g.bias.assign(k, T(0));
  // Input gradient: dx[b][ci][si][sj] = sum over the outputs that read it.
  for (int b = 0; b < n; ++b)             // batch
    for (int ci = 0; ci < c; ++ci)        // input channel
      for (int si = 0; si < h; ++si)      // input row
        for (int sj = 0; sj < w; ++sj) {  // input column
          double sum = 0.0;
          for (int o = 0; o < k; ++o)              // output channel
            for (int dyk = 0; dyk < 3; ++dyk)      // kernel row
              for (int dxk = 0; dxk < 3; ++dxk) {  // kernel column
                const int i = si - dyk + 1, j = sj - dxk + 1;
                if (i < 0 || i >= h || j < 0 || j >= w) continue;
                sum += static_cast<double>(weight[((o * c + ci) * 3 + dyk) * 3 + dxk]) *
                       dy[((static_cast<std::size_t>(b) * k + o) * h + i) * w + j];
              }
          g.input[((static_cast<std::size_t>(b) * c + ci) * h + si) * w + sj] = static_cast<T>(sum);
        }
  // Weight gradient: dW[o][ci][dy][dx] = sum over batch and output positions.
  for (int o = 0; o < k; ++o)                // output channel
    for (int ci = 0; ci < c; ++ci)           // input channel
      for (int dyk = 0; dyk < 3; ++dyk)      // kernel row
        for (int dxk = 0; dxk < 3; ++dxk) {  // kernel column
          double sum = 0.0;
          for (int b = 0; b < n; ++b)        // batch
            for (int i = 0; i < h; ++i)      // output row
              for (int j = 0; j < w; ++j) {  // output column
                const int si = i + dyk - 1, sj = j + dxk - 1;
                if (si < 0 || si >= h || sj < 0 || sj >= w) continue;
                sum += static_cast<double>(x[((static_cast<std::size_t>(b) * c + ci) * h + si) * w + sj]) *
                       dy[((static_cast<std::size_t>(b) * k + o) * h + i) * w + j];
              }
          g.weight[((o * c + ci) * 3 + dyk) * 3 + dxk] = static_cast<T>(sum);
        }
  // Bias gradient: db[o] = sum of dy over batch and positions.
  for (int o = 0; o < k; ++o) {  // output channel
    double sum = 0.0;
    for (int b = 0; b < n; ++b)      // batch
      for (int i = 0; i < h; ++i)    // output row
        for (int j = 0; j < w; ++j)  // output column
          sum += dy[((static_cast<std::size_t>(b) * k + o) * h + i) * w + j];
    g.bias[o] = static_cast<T>(sum);
  }
  return g;
}

}  // namespace patchseg::nn::reference
