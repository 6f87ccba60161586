// Spectral diffusion (nn/layers/spectral_diffusion.hpp) and the column
// bookkeeping of a diffusion block (nn/models/diffusion_net.hpp). The GEMMs
// with the eigenbasis run elsewhere (nn/gemm.hpp); these are the elementwise
// steps between them. Reductions run in a fixed order (no atomics).

// out[r][c] = scale[r] * x[r][c] for a rows x cols matrix: the mass matrix
// applied to per-vertex features, or a weight per row of a gradient.
__kernel void spectral_diffusion_scale_rows(__global const float* x, __global const float* scale, __global float* out,
                                            const int rows, const int cols) {
  const int i = get_global_id(0);
  if (i >= rows * cols) return;
  out[i] = scale[i / cols] * x[i];
}

// out[k][c] = exp(-lambda[k] * max(t[c], 0)) * coeffs[k][c] for a
// K x C matrix of spectral coefficients.
__kernel void spectral_diffusion_decay(__global const float* coeffs, __global const float* eigenvalues,
                                       __global const float* times, __global float* out, const int k, const int cols) {
  const int i = get_global_id(0);
  if (i >= k * cols) return;
  const float t = fmax(times[i % cols], 0.0f);
  out[i] = exp(-eigenvalues[i / cols] * t) * coeffs[i];
}

// grad[c] = sum over k of -lambda[k] exp(-lambda[k] t[c]) coeffs[k][c] dout[k][c]
// where t[c] >= 0, else 0 (the time is clamped at 0): one work-item per
// channel summing the eigenpairs in order.
__kernel void spectral_diffusion_time_grad(__global const float* coeffs, __global const float* decayed_grad,
                                           __global const float* eigenvalues, __global const float* times,
                                           __global float* grad, const int k, const int cols) {
  const int c = get_global_id(0);
  if (c >= cols) return;
  const float t = times[c];
  float sum = 0.0f;
  if (t >= 0.0f) {
    for (int j = 0; j < k; ++j) {
      const size_t i = (size_t)j * cols + c;
      const float lambda = eigenvalues[j];
      sum -= lambda * exp(-lambda * t) * coeffs[i] * decayed_grad[i];
    }
  }
  grad[c] = sum;
}

// out = [a | b] row by row: a rows x ca, b rows x cb, out rows x (ca + cb).
__kernel void spectral_diffusion_concat_columns(__global const float* a, __global const float* b, __global float* out,
                                                const int rows, const int ca, const int cb) {
  const int i = get_global_id(0);
  const int cols = ca + cb;
  if (i >= rows * cols) return;
  const int r = i / cols, c = i % cols;
  out[i] = c < ca ? a[(size_t)r * ca + c] : b[(size_t)r * cb + (c - ca)];
}

// The inverse: a and b from z = [a | b].
__kernel void spectral_diffusion_split_columns(__global const float* z, __global float* a, __global float* b,
                                               const int rows, const int ca, const int cb) {
  const int i = get_global_id(0);
  const int cols = ca + cb;
  if (i >= rows * cols) return;
  const int r = i / cols, c = i % cols;
  if (c < ca)
    a[(size_t)r * ca + c] = z[i];
  else
    b[(size_t)r * cb + (c - ca)] = z[i];
}

// out = a + b, elementwise (a residual connection and its gradient).
__kernel void spectral_diffusion_add(__global const float* a, __global const float* b, __global float* out,
                                     const int n) {
  const int i = get_global_id(0);
  if (i >= n) return;
  out[i] = a[i] + b[i];
}

// logits[r][k] += log(max(x[r][k], floor)) for k < classes, x rows x features:
// the network's output as a correction of the class probabilities it reads.
__kernel void spectral_diffusion_add_log_inputs(__global float* logits, __global const float* x, const int rows,
                                                const int classes, const int features, const float floor_value) {
  const int i = get_global_id(0);
  if (i >= rows * classes) return;
  const int r = i / classes, k = i % classes;
  logits[i] += log(fmax(x[(size_t)r * features + k], floor_value));
}
