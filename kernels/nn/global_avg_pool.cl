// Global average pooling: y[n][c] = mean of x[n][c][.][.] over the H*W plane,
// summed in row-major order (deterministic); its backward spreads dy[n][c] / (H*W)
// over the plane. One work-item per (n, c) plane.

__kernel void global_avg_pool_forward(__global const float* x, const int planes, const int plane, __global float* y) {
  const int p = get_global_id(0);
  if (p >= planes) return;
  __global const float* src = x + (size_t)p * plane;
  float sum = 0.0f;
  for (int i = 0; i < plane; ++i) sum += src[i];
  y[p] = sum / (float)plane;
}

__kernel void global_avg_pool_backward(__global const float* dy, const int planes, const int plane,
                                       __global float* dx) {
  const int p = get_global_id(0);
  if (p >= planes) return;
  const float g = dy[p] / (float)plane;
  __global float* dst = dx + (size_t)p * plane;
  for (int i = 0; i < plane; ++i) dst[i] = g;
}
