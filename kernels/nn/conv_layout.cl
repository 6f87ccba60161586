// Layout changes around the convolution GEMM: the GEMM works on
// K x (N*H*W) matrices, tensors are N x K x H x W.

// y[n][k][p] = t[k][n*P + p] + bias[k]   (P = H*W)
__kernel void conv_knp_to_nkp_bias(__global const float* t, __global const float* bias,
                                   const int channels, const int plane, const int batch,
                                   __global float* y) {
  const int i = get_global_id(0);
  if (i >= batch * channels * plane) return;
  const int p = i % plane;
  const int k = (i / plane) % channels;
  const int n = i / (plane * channels);
  y[i] = t[((size_t)k * batch + n) * plane + p] + bias[k];
}

// t[k][n*P + p] = y[n][k][p]
__kernel void conv_nkp_to_knp(__global const float* y, const int channels, const int plane,
                              const int batch, __global float* t) {
  const int i = get_global_id(0);
  if (i >= batch * channels * plane) return;
  const int p = i % plane;
  const int n = (i / plane) % batch;
  const int k = i / (plane * batch);
  t[i] = y[((size_t)n * channels + k) * plane + p];
}
