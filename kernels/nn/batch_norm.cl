// Batch normalization over N x C x H x W, per channel c across n, h, w
// (M = N*H*W values per channel). Channel reductions use one work-group of
// REDUCE_WG items per channel with a fixed summation order (strided partial
// sums, then a tree in local memory): no atomics, bit-reproducible.
#ifndef REDUCE_WG
#define REDUCE_WG 64  // a power of two
#endif

// Sums `expr` (of the flat index i_) over a channel's M entries into
// partial[0]: item l adds the planes of samples l, l + REDUCE_WG, ... in
// order, then a fixed tree in local memory.
#define CHANNEL_REDUCE(partial, expr)                                  \
  {                                                                    \
    float acc_ = 0.0f;                                                 \
    for (int n_ = l; n_ < batch; n_ += REDUCE_WG) {                    \
      const size_t first_ = ((size_t)n_ * channels + c) * plane;       \
      for (size_t i_ = first_; i_ < first_ + plane; ++i_) acc_ += (expr); \
    }                                                                  \
    partial[l] = acc_;                                                 \
    barrier(CLK_LOCAL_MEM_FENCE);                                      \
    for (int s_ = REDUCE_WG / 2; s_ > 0; s_ >>= 1) {                   \
      if (l < s_) partial[l] += partial[l + s_];                       \
      barrier(CLK_LOCAL_MEM_FENCE);                                    \
    }                                                                  \
  }

// Training statistics: mean[c] and the biased variance var[c] (two passes:
// mean first, then the mean squared deviation).
__kernel __attribute__((reqd_work_group_size(REDUCE_WG, 1, 1)))
void batch_norm_stats(__global const float* x, const int batch, const int channels,
                      const int plane, __global float* mean, __global float* var) {
  __local float partial[REDUCE_WG];
  const int l = get_local_id(0);
  const int c = get_group_id(0);
  const int count = batch * plane;
  CHANNEL_REDUCE(partial, x[i_]);
  const float mu = partial[0] / (float)count;
  barrier(CLK_LOCAL_MEM_FENCE);
  CHANNEL_REDUCE(partial, (x[i_] - mu) * (x[i_] - mu));
  if (l == 0) {
    mean[c] = mu;
    var[c] = partial[0] / (float)count;
  }
}

// y = gamma * (x - mean) * inv_std + beta with inv_std = 1 / sqrt(var + eps).
// One work-item per (channel, sample) plane.
__kernel void batch_norm_forward(__global const float* x, __global const float* mean,
                                 __global const float* var, __global const float* gamma,
                                 __global const float* beta, const float eps, const int batch,
                                 const int channels, const int plane, __global float* y) {
  const int c = get_global_id(0);
  const int n = get_global_id(1);
  if (c >= channels || n >= batch) return;
  const float inv_std = 1.0f / sqrt(var[c] + eps);
  const float mu = mean[c], g = gamma[c], b = beta[c];
  const size_t first = ((size_t)n * channels + c) * plane;
  for (size_t i = first; i < first + plane; ++i) y[i] = g * ((x[i] - mu) * inv_std) + b;
}

// running = (1 - momentum) * running + momentum * batch statistic; the
// running variance takes the unbiased batch variance var * M / (M - 1).
__kernel void batch_norm_update_running(__global const float* mean, __global const float* var,
                                        const int channels, const int count, const float momentum,
                                        __global float* running_mean, __global float* running_var) {
  const int c = get_global_id(0);
  if (c >= channels) return;
  const float unbiased = count > 1 ? var[c] * (float)count / (float)(count - 1) : var[c];
  running_mean[c] = (1.0f - momentum) * running_mean[c] + momentum * mean[c];
  running_var[c] = (1.0f - momentum) * running_var[c] + momentum * unbiased;
}

// Parameter gradients: beta_grad[c] = sum dy, gamma_grad[c] = sum dy * xhat.
__kernel __attribute__((reqd_work_group_size(REDUCE_WG, 1, 1)))
void batch_norm_param_grads(__global const float* x, __global const float* dy,
                            __global const float* mean, __global const float* var,
                            const float eps, const int batch, const int channels, const int plane,
                            __global float* gamma_grad, __global float* beta_grad) {
  __local float partial[REDUCE_WG];
  const int l = get_local_id(0);
  const int c = get_group_id(0);
  const int count = batch * plane;
  const float mu = mean[c];
  const float inv_std = 1.0f / sqrt(var[c] + eps);
  CHANNEL_REDUCE(partial, dy[i_]);
  const float sum_dy = partial[0];
  barrier(CLK_LOCAL_MEM_FENCE);
  CHANNEL_REDUCE(partial, dy[i_] * ((x[i_] - mu) * inv_std));
  if (l == 0) {
    beta_grad[c] = sum_dy;
    gamma_grad[c] = partial[0];
  }
}

// Input gradient. Training mode (batch statistics):
//   dx = gamma * inv_std * (dy - (beta_grad + xhat * gamma_grad) / M)
// Evaluation mode (fixed statistics): dx = gamma * inv_std * dy.
// One work-item per (channel, sample) plane.
__kernel void batch_norm_backward_input(__global const float* x, __global const float* dy,
                                        __global const float* mean, __global const float* var,
                                        __global const float* gamma,
                                        __global const float* gamma_grad,
                                        __global const float* beta_grad, const float eps,
                                        const int batch, const int channels, const int plane,
                                        const int training, __global float* dx) {
  const int c = get_global_id(0);
  const int n = get_global_id(1);
  if (c >= channels || n >= batch) return;
  const float inv_std = 1.0f / sqrt(var[c] + eps);
  const float scale = gamma[c] * inv_std;
  const size_t first = ((size_t)n * channels + c) * plane;
  if (training) {
    const float count = (float)(batch * plane);
    const float mu = mean[c], gb = beta_grad[c], gg = gamma_grad[c];
    for (size_t i = first; i < first + plane; ++i) {
      const float xhat = (x[i] - mu) * inv_std;
      dx[i] = scale * (dy[i] - (gb + xhat * gg) / count);
    }
  } else {
    for (size_t i = first; i < first + plane; ++i) dx[i] = scale * dy[i];
  }
}
