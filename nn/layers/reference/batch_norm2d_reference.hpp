#pragma once
// Reference batch normalization over N x C x H x W (statistics per channel
// over n, h, w), double accumulation. Training mode normalises with the batch
// mean and biased variance; evaluation mode with the given running statistics.

#include <cmath>
#include <vector>

namespace patchseg::nn::reference {

template <typename T>
struct BatchNormForward {
  std::vector<T> output;
  std::vector<double> mean, var;                  // the statistics used (batch or running)
  std::vector<double> running_mean, running_var;  // after the update (training)
};

template <typename T>
BatchNormForward<T> batch_norm2d_forward(const std::vector<T>& x, int n, int c, int h, int w,
                                         const std::vector<T>& gamma, const std::vector<T>& beta,
                                         const std::vector<double>& running_mean,
                                         const std::vector<double>& running_var, bool training, double eps,
                                         double momentum) {
  BatchNormForward<T> r;
  r.output.resize(x.size());
  r.mean = running_mean;
  r.var = running_var;
  r.running_mean = running_mean;
  r.running_var = running_var;
  const int plane = h * w;
  const double count = static_cast<double>(n) * plane;
  for (int ch = 0; ch < c; ++ch) {  // channel
    if (training) {
      double sum = 0.0;
      for (int b = 0; b < n; ++b)        // batch
        for (int p = 0; p < plane; ++p)  // position
          sum += x[(static_cast<std::size_t>(b) * c + ch) * plane + p];
      const double mean = sum / count;
      double sq = 0.0;
      for (int b = 0; b < n; ++b)          // batch
        for (int p = 0; p < plane; ++p) {  // position
          const double d = x[(static_cast<std::size_t>(b) * c + ch) * plane + p] - mean;
          sq += d * d;
        }
      r.mean[ch] = mean;
      r.var[ch] = sq / count;
      const double unbiased = count > 1 ? r.var[ch] * count / (count - 1) : r.var[ch];
      r.running_mean[ch] = (1 - momentum) * running_mean[ch] + momentum * mean;
      r.running_var[ch] = (1 - momentum) * running_var[ch] + momentum * unbiased;
    }
    const double inv_std = 1.0 / std::sqrt(r.var[ch] + eps);
    for (int b = 0; b < n; ++b)          // batch
      for (int p = 0; p < plane; ++p) {  // position
        const std::size_t i = (static_cast<std::size_t>(b) * c + ch) * plane + p;
        r.output[i] = static_cast<T>(gamma[ch] * ((x[i] - r.mean[ch]) * inv_std) + beta[ch]);
      }
  }
  return r;
}

template <typename T>
struct BatchNormGrads {
  std::vector<T> input, gamma, beta;
};

// Gradients of sum(dy * y) for the statistics of `forward` (in training mode
// through the batch statistics, in evaluation mode with them fixed).
template <typename T>
BatchNormGrads<T> batch_norm2d_backward(const std::vector<T>& x, int n, int c, int h, int w,
                                        const std::vector<T>& gamma, const BatchNormForward<T>& forward, bool training,
                                        double eps, const std::vector<T>& dy) {
  BatchNormGrads<T> g;
  g.input.resize(x.size());
  g.gamma.resize(c);
  g.beta.resize(c);
  const int plane = h * w;
  const double count = static_cast<double>(n) * plane;
  for (int ch = 0; ch < c; ++ch) {  // channel
    const double inv_std = 1.0 / std::sqrt(forward.var[ch] + eps);
    double sum_dy = 0.0, sum_dy_xhat = 0.0;
    for (int b = 0; b < n; ++b)          // batch
      for (int p = 0; p < plane; ++p) {  // position
        const std::size_t i = (static_cast<std::size_t>(b) * c + ch) * plane + p;
        sum_dy += dy[i];
        sum_dy_xhat += dy[i] * ((x[i] - forward.mean[ch]) * inv_std);
      }
    g.beta[ch] = static_cast<T>(sum_dy);
    g.gamma[ch] = static_cast<T>(sum_dy_xhat);
    for (int b = 0; b < n; ++b)          // batch
      for (int p = 0; p < plane; ++p) {  // position
        const std::size_t i = (static_cast<std::size_t>(b) * c + ch) * plane + p;
        const double xhat = (x[i] - forward.mean[ch]) * inv_std;
        const double d = training ? dy[i] - (sum_dy + xhat * sum_dy_xhat) / count : dy[i];
        g.input[i] = static_cast<T>(gamma[ch] * inv_std * d);
      }
  }
  return g;
}

}  // namespace patchseg::nn::reference
