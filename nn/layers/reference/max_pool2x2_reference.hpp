#pragma once
// Reference 2 x 2 max pooling, stride 2, floor output size; ties keep the
// first element in row-major window order. x N x C x H x W -> y N x C x H/2 x W/2.

#include <vector>

namespace patchseg::nn::reference {

template <typename T>
struct MaxPoolResult {
  std::vector<T> output;
  std::vector<int> argmax;  // flat index into x of each output's maximum
};

template <typename T>
MaxPoolResult<T> max_pool2x2_forward(const std::vector<T>& x, int n, int c, int h, int w) {
  const int ho = h / 2, wo = w / 2;
  MaxPoolResult<T> r;
  r.output.resize(static_cast<std::size_t>(n) * c * ho * wo);
  r.argmax.resize(r.output.size());
  for (int b = 0; b < n; ++b)           // batch
    for (int ch = 0; ch < c; ++ch)      // channel
      for (int i = 0; i < ho; ++i)      // output row
        for (int j = 0; j < wo; ++j) {  // output column
          int best = -1;
          for (int di = 0; di < 2; ++di)      // window row
            for (int dj = 0; dj < 2; ++dj) {  // window column
              const int idx = ((b * c + ch) * h + 2 * i + di) * w + 2 * j + dj;
              if (best < 0 || x[idx] > x[best]) best = idx;
            }
          const std::size_t o = ((static_cast<std::size_t>(b) * c + ch) * ho + i) * wo + j;
          r.output[o] = x[best];
          r.argmax[o] = best;
        }
  return r;
}

// dx[argmax[o]] = dy[o]; every other input element 0.
template <typename T>
std::vector<T> max_pool2x2_backward(const std::vector<int>& argmax, const std::vector<T>& dy, std::size_t input_size) {
  std::vector<T> dx(input_size, T(0));
  for (std::size_t o = 0; o < dy.size(); ++o) dx[argmax[o]] += dy[o];  // output element
  return dx;
}

}  // namespace patchseg::nn::reference
