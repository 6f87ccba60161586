// Batch normalization over N x C x H x W, per channel c across n, h, w
// (M = N*H*W values per channel), optionally with the ReLU that follows it
// applied in the same pass (relu = 1: y = max(bn(x), 0), and the backward
// kernels take dy of that output, passing it where y > 0).
//
// Planes are indexed p = n * C + c (the memory order). Per-channel sums take
// two steps in a fixed order, so results are bit-reproducible without
// atomics: one work-item per plane reduces its plane into a partial, then one
// work-item per channel adds the N partials of its channel in sample order.
// Plane loops run four values at a time (vload4 needs no alignment) and
// finish the last plane % 4 one by one.

// The mean and the summed squared deviation of one plane (two passes over the
// plane, which is in cache for the second).
__kernel void batch_norm_plane_moments(__global const float* x, const int planes, const int plane,
                                       __global float* partial_mean, __global float* partial_m2) {
  const int p = get_global_id(0);
  if (p >= planes) return;
  __global const float* v = x + (size_t)p * plane;
  float4 sum4 = 0.0f;
  int i = 0;
  for (; i + 4 <= plane; i += 4) sum4 += vload4(0, v + i);
  float sum = (sum4.x + sum4.y) + (sum4.z + sum4.w);
  for (; i < plane; ++i) sum += v[i];
  const float mu = sum / (float)plane;
  float4 sq4 = 0.0f;
  i = 0;
  for (; i + 4 <= plane; i += 4) {
    const float4 d = vload4(0, v + i) - mu;
    sq4 = fma(d, d, sq4);
  }
  float sq = (sq4.x + sq4.y) + (sq4.z + sq4.w);
  for (; i < plane; ++i) sq = fma(v[i] - mu, v[i] - mu, sq);
  partial_mean[p] = mu;
  partial_m2[p] = sq;
}

// Training statistics of channel c from its planes' moments (all planes hold
// `plane` values): mean = mean of the plane means, M2 = sum of the plane M2 +
// plane * sum (plane mean - mean)^2 (Chan et al.), var = M2 / M the biased
// variance. Then the running statistics: running = (1 - momentum) running +
// momentum batch, the running variance from the unbiased var * M / (M - 1).
__kernel void batch_norm_merge_moments(__global const float* partial_mean, __global const float* partial_m2,
                                       const int batch, const int channels, const int plane, const float momentum,
                                       __global float* mean, __global float* var, __global float* running_mean,
                                       __global float* running_var) {
  const int c = get_global_id(0);
  if (c >= channels) return;
  float sum = 0.0f;
  for (int n = 0; n < batch; ++n) sum += partial_mean[n * channels + c];
  const float mu = sum / (float)batch;
  float within = 0.0f, between = 0.0f;
  for (int n = 0; n < batch; ++n) {
    const float d = partial_mean[n * channels + c] - mu;
    within += partial_m2[n * channels + c];
    between = fma(d, d, between);
  }
  const int count = batch * plane;
  const float biased = (within + (float)plane * between) / (float)count;
  mean[c] = mu;
  var[c] = biased;
  const float unbiased = count > 1 ? biased * (float)count / (float)(count - 1) : biased;
  running_mean[c] = (1.0f - momentum) * running_mean[c] + momentum * mu;
  running_var[c] = (1.0f - momentum) * running_var[c] + momentum * unbiased;
}

// y = gamma * (x - mean) * inv_std + beta with inv_std = 1 / sqrt(var + eps),
// then max(y, 0) if relu. One work-item per plane.
__kernel void batch_norm_forward(__global const float* x, __global const float* mean, __global const float* var,
                                 __global const float* gamma, __global const float* beta, const float eps,
                                 const int channels, const int planes, const int plane, const int relu,
                                 __global float* y) {
  const int p = get_global_id(0);
  if (p >= planes) return;
  const int c = p % channels;
  const float scale = gamma[c] / sqrt(var[c] + eps);
  const float mu = mean[c], b = beta[c];
  const float floor_value = relu ? 0.0f : -INFINITY;
  const size_t first = (size_t)p * plane;
  __global const float* in = x + first;
  __global float* out = y + first;
  int i = 0;
  for (; i + 4 <= plane; i += 4) vstore4(fmax(fma(vload4(0, in + i) - mu, scale, b), floor_value), 0, out + i);
  for (; i < plane; ++i) out[i] = fmax(fma(in[i] - mu, scale, b), floor_value);
}

// The gradient reaching the batch norm: dy, or with relu dy where the output
// y is positive.
#define MASKED_GRAD4(i) \
  (relu ? select((float4)0.0f, vload4(0, dy + (i)), vload4(0, y + (i)) > 0.0f) : vload4(0, dy + (i)))
#define MASKED_GRAD(i) (relu ? (y[i] > 0.0f ? dy[i] : 0.0f) : dy[i])

// Per plane: the sums of the gradient g and of g * (x - mean).
__kernel void batch_norm_plane_grads(__global const float* x, __global const float* y, __global const float* dy,
                                     __global const float* mean, const int channels, const int planes, const int plane,
                                     const int relu, __global float* partial_g, __global float* partial_g_centered) {
  const int p = get_global_id(0);
  if (p >= planes) return;
  const float mu = mean[p % channels];
  const size_t first = (size_t)p * plane;
  float4 g4 = 0.0f, gc4 = 0.0f;
  int i = 0;
  for (; i + 4 <= plane; i += 4) {
    const float4 g = MASKED_GRAD4(first + i);
    g4 += g;
    gc4 = fma(g, vload4(0, x + first + i) - mu, gc4);
  }
  float g_sum = (g4.x + g4.y) + (g4.z + g4.w);
  float gc_sum = (gc4.x + gc4.y) + (gc4.z + gc4.w);
  for (; i < plane; ++i) {
    const float g = MASKED_GRAD(first + i);
    g_sum += g;
    gc_sum = fma(g, x[first + i] - mu, gc_sum);
  }
  partial_g[p] = g_sum;
  partial_g_centered[p] = gc_sum;
}

// Parameter gradients of channel c from its planes' sums, in sample order:
// beta_grad = sum g, gamma_grad = sum g * xhat = inv_std * sum g * (x - mean).
__kernel void batch_norm_merge_grads(__global const float* partial_g, __global const float* partial_g_centered,
                                     __global const float* var, const float eps, const int batch, const int channels,
                                     __global float* gamma_grad, __global float* beta_grad) {
  const int c = get_global_id(0);
  if (c >= channels) return;
  float g = 0.0f, gc = 0.0f;
  for (int n = 0; n < batch; ++n) {
    g += partial_g[n * channels + c];
    gc += partial_g_centered[n * channels + c];
  }
  beta_grad[c] = g;
  gamma_grad[c] = gc / sqrt(var[c] + eps);
}

// Input gradient. Training mode (batch statistics):
//   dx = gamma * inv_std * (g - (beta_grad + xhat * gamma_grad) / M)
// Evaluation mode (fixed statistics): dx = gamma * inv_std * g.
// One work-item per plane.
__kernel void batch_norm_backward_input(__global const float* x, __global const float* y, __global const float* dy,
                                        __global const float* mean, __global const float* var,
                                        __global const float* gamma, __global const float* gamma_grad,
                                        __global const float* beta_grad, const float eps, const int batch,
                                        const int channels, const int planes, const int plane, const int relu,
                                        const int training, __global float* dx) {
  const int p = get_global_id(0);
  if (p >= planes) return;
  const int c = p % channels;
  const float inv_std = 1.0f / sqrt(var[c] + eps);
  const float scale = gamma[c] * inv_std;
  const size_t first = (size_t)p * plane;
  // dx = scale * g - (shift + (x - mean) * slope): zero shift and slope in
  // evaluation mode.
  const float count = (float)batch * (float)plane;
  const float shift = training ? scale * beta_grad[c] / count : 0.0f;
  const float slope = training ? scale * inv_std * gamma_grad[c] / count : 0.0f;
  const float mu = mean[c];
  int i = 0;
  for (; i + 4 <= plane; i += 4) {
    const float4 g = MASKED_GRAD4(first + i);
    const float4 centered = vload4(0, x + first + i) - mu;
    vstore4(fma(g, scale, -fma(centered, slope, shift)), 0, dx + first + i);
  }
  for (; i < plane; ++i) {
    const float g = MASKED_GRAD(first + i);
    dx[first + i] = fma(g, scale, -fma(x[first + i] - mu, slope, shift));
  }
}
