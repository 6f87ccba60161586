// Layout changes around the convolution GEMM: the GEMM works on
// K x (N*H*W) matrices, tensors are N x K x H x W. One work-item per
// (k, n) plane of P = H*W contiguous values, looped.

// t[k][n*P + p] = y[n][k][p]
__kernel void conv_nkp_to_knp(__global const float* y, const int channels, const int plane, const int batch,
                              __global float* t) {
  const int k = get_global_id(0);
  const int n = get_global_id(1);
  if (k >= channels) return;
  __global const float* src = y + ((size_t)n * channels + k) * plane;
  __global float* dst = t + ((size_t)k * batch + n) * plane;
  for (int p = 0; p < plane; ++p) dst[p] = src[p];
}

// The per-channel affine map applied as the GEMM output is reordered: scale 1
// and offset b for the plain convolution, or an evaluation-mode batch norm
// (running statistics) and the bias folded into one,
//   scale[k] = gamma[k] / sqrt(var[k] + eps),
//   offset[k] = beta[k] + scale[k] * (bias[k] - mean[k]).
__kernel void conv_bn_eval_affine(__global const float* gamma, __global const float* beta, __global const float* mean,
                                  __global const float* var, const float eps, __global const float* bias,
                                  const int channels, __global float* scale, __global float* offset) {
  const int k = get_global_id(0);
  if (k >= channels) return;
  const float s = gamma[k] / sqrt(var[k] + eps);
  scale[k] = s;
  offset[k] = beta[k] + s * (bias[k] - mean[k]);
}

// y[n][k][p] = f(scale[k] * t[k][n*P + p] + offset[k]), f the ReLU when
// `relu` is non-zero, else the identity.
__kernel void conv_knp_to_nkp_affine(__global const float* t, __global const float* scale, __global const float* offset,
                                     const int relu, const int channels, const int plane, const int batch,
                                     __global float* y) {
  const int k = get_global_id(0);
  const int n = get_global_id(1);
  if (k >= channels) return;
  __global const float* src = t + ((size_t)k * batch + n) * plane;
  __global float* dst = y + ((size_t)n * channels + k) * plane;
  const float s = scale[k], o = offset[k];
  if (relu) {
    for (int p = 0; p < plane; ++p) dst[p] = fmax(s * src[p] + o, 0.0f);
  } else {
    for (int p = 0; p < plane; ++p) dst[p] = s * src[p] + o;
  }
}
