// The residual addition of a ResNet block, y = f(a + b) with f the ReLU when
// `relu` is non-zero, else the identity; its backward passes dy where y > 0
// (or everywhere without the ReLU) to both summands.

__kernel void residual_add_forward(__global const float* a, __global const float* b, const int n, const int relu,
                                   __global float* y) {
  const int i = get_global_id(0);
  if (i >= n) return;
  const float sum = a[i] + b[i];
  y[i] = relu && !(sum > 0.0f) ? 0.0f : sum;
}

__kernel void residual_add_backward(__global const float* y, __global const float* dy, const int n, const int relu,
                                    __global float* dsum) {
  const int i = get_global_id(0);
  if (i >= n) return;
  dsum[i] = relu && !(y[i] > 0.0f) ? 0.0f : dy[i];
}
