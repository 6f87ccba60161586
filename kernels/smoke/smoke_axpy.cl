// y = a * x + y: the smallest kernel that proves a device compiles and runs code.
__kernel void smoke_axpy(const float a, __global const float* x, __global float* y, const int n) {
  const int i = get_global_id(0);
  if (i < n) y[i] = a * x[i] + y[i];
}
