// Layout changes around the convolution GEMM: the GEMM works on
// K x (N*H*W) matrices, tensors are N x K x H x W. One work-item per
// (k, n) plane of P = H*W contiguous values, looped.

// y[n][k][p] = t[k][n*P + p] + bias[k]
__kernel void conv_knp_to_nkp_bias(__global const float* t, __global const float* bias,
                                   const int channels, const int plane, const int batch,
                                   __global float* y) {
  const int k = get_global_id(0);
  const int n = get_global_id(1);
  if (k >= channels) return;
  __global const float* src = t + ((size_t)k * batch + n) * plane;
  __global float* dst = y + ((size_t)n * channels + k) * plane;
  const float b = bias[k];
  for (int p = 0; p < plane; ++p) dst[p] = src[p] + b;
}

// t[k][n*P + p] = y[n][k][p]
__kernel void conv_nkp_to_knp(__global const float* y, const int channels, const int plane,
                              const int batch, __global float* t) {
  const int k = get_global_id(0);
  const int n = get_global_id(1);
  if (k >= channels) return;
  __global const float* src = y + ((size_t)n * channels + k) * plane;
  __global float* dst = t + ((size_t)k * batch + n) * plane;
  for (int p = 0; p < plane; ++p) dst[p] = src[p];
}
