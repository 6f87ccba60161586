#pragma once
// Reference spectral diffusion (see nn/layers/spectral_diffusion.hpp):
//   y[v][c] = sum_k Phi[v][k] exp(-lambda[k] max(t[c], 0)) sum_u Phi[u][k] M[u] x[u][c]
// x V x C, Phi V x K, lambda K, M V, t C; double accumulation.

#include <algorithm>
#include <cmath>
#include <vector>

namespace patchseg::nn::reference {

// S[k][c] = sum_u Phi[u][k] M[u] x[u][c]: the spectral coefficients.
template <typename T>
std::vector<double> spectral_coefficients(const std::vector<T>& x, int v, int c, const std::vector<T>& basis, int k,
                                          const std::vector<T>& mass) {
  std::vector<double> s(static_cast<std::size_t>(k) * c, 0.0);
  for (int e = 0; e < k; ++e)       // eigenpair
    for (int ch = 0; ch < c; ++ch)  // channel
      for (int u = 0; u < v; ++u)   // vertex
        s[static_cast<std::size_t>(e) * c + ch] += static_cast<double>(basis[static_cast<std::size_t>(u) * k + e]) *
                                                   mass[u] * x[static_cast<std::size_t>(u) * c + ch];
  return s;
}

template <typename T>
double spectral_decay(const std::vector<T>& eigenvalues, const std::vector<T>& times, int e, int ch) {
  return std::exp(-static_cast<double>(eigenvalues[e]) * std::max(static_cast<double>(times[ch]), 0.0));
}

template <typename T>
std::vector<T> spectral_diffusion_forward(const std::vector<T>& x, int v, int c, const std::vector<T>& basis, int k,
                                          const std::vector<T>& eigenvalues, const std::vector<T>& mass,
                                          const std::vector<T>& times) {
  const std::vector<double> s = spectral_coefficients(x, v, c, basis, k, mass);
  std::vector<T> y(static_cast<std::size_t>(v) * c);
  for (int u = 0; u < v; ++u)         // vertex
    for (int ch = 0; ch < c; ++ch) {  // channel
      double sum = 0.0;
      for (int e = 0; e < k; ++e)  // eigenpair
        sum += basis[static_cast<std::size_t>(u) * k + e] * spectral_decay(eigenvalues, times, e, ch) *
               s[static_cast<std::size_t>(e) * c + ch];
      y[static_cast<std::size_t>(u) * c + ch] = static_cast<T>(sum);
    }
  return y;
}

template <typename T>
struct SpectralDiffusionGrads {
  std::vector<T> input, time;
};

// Gradients of sum(dy * y) with respect to x and t (0 for t < 0).
template <typename T>
SpectralDiffusionGrads<T> spectral_diffusion_backward(const std::vector<T>& x, int v, int c,
                                                      const std::vector<T>& basis, int k,
                                                      const std::vector<T>& eigenvalues, const std::vector<T>& mass,
                                                      const std::vector<T>& times, const std::vector<T>& dy) {
  const std::vector<double> s = spectral_coefficients(x, v, c, basis, k, mass);
  const std::vector<double> g = spectral_coefficients(dy, v, c, basis, k, std::vector<T>(v, T(1)));
  SpectralDiffusionGrads<T> grads;
  grads.input.resize(x.size());
  grads.time.assign(c, T(0));
  for (int u = 0; u < v; ++u)         // vertex
    for (int ch = 0; ch < c; ++ch) {  // channel
      double sum = 0.0;
      for (int e = 0; e < k; ++e)  // eigenpair
        sum += basis[static_cast<std::size_t>(u) * k + e] * spectral_decay(eigenvalues, times, e, ch) *
               g[static_cast<std::size_t>(e) * c + ch];
      grads.input[static_cast<std::size_t>(u) * c + ch] = static_cast<T>(mass[u] * sum);
    }
  for (int ch = 0; ch < c; ++ch) {  // channel
    if (times[ch] < 0) continue;
    double sum = 0.0;
    for (int e = 0; e < k; ++e) {  // eigenpair
      const std::size_t i = static_cast<std::size_t>(e) * c + ch;
      sum -= eigenvalues[e] * spectral_decay(eigenvalues, times, e, ch) * s[i] * g[i];
    }
    grads.time[ch] = static_cast<T>(sum);
  }
  return grads;
}

}  // namespace patchseg::nn::reference
