// Rectified linear unit: y = max(x, 0); dx = dy where x > 0, else 0.

__kernel void relu_forward(__global const float* x, const int n, __global float* y) {
  const int i = get_global_id(0);
  if (i < n) y[i] = x[i] > 0.0f ? x[i] : 0.0f;
}

__kernel void relu_backward(__global const float* x, __global const float* dy, const int n, __global float* dx) {
  const int i = get_global_id(0);
  if (i < n) dx[i] = x[i] > 0.0f ? dy[i] : 0.0f;
}
