// Bias addition and bias gradients. Reductions run in a fixed order (no
// atomics), so results are bit-reproducible on a given device.
#ifndef REDUCE_WG
#define REDUCE_WG 64  // work-group size of row_sums; a power of two
#endif

// y[r][c] += bias[c] for a rows x cols matrix (fully connected layers).
__kernel void bias_add_rows(__global float* y, __global const float* bias, const int rows, const int cols) {
  const int i = get_global_id(0);
  if (i >= rows * cols) return;
  y[i] += bias[i % cols];
}

// grad[c] = sum over r of dy[r][c] (fully connected bias gradient), one
// work-item per column summing the rows in order.
__kernel void column_sums(__global const float* dy, const int rows, const int cols, __global float* grad) {
  const int c = get_global_id(0);
  if (c >= cols) return;
  float sum = 0.0f;
  for (int r = 0; r < rows; ++r) sum += dy[(size_t)r * cols + c];
  grad[c] = sum;
}

// grad[r] = sum over c of row r of the matrix at element `offset` of m
// (convolution bias gradients: over dY in the K x (N*H*W) layout, or over one
// of Winograd's 16 slices).
// One work-group of REDUCE_WG items per row: item l sums columns l,
// l + REDUCE_WG, ... in order, then a fixed tree in local memory.
__kernel __attribute__((reqd_work_group_size(REDUCE_WG, 1, 1))) void row_sums(__global const float* m, const int offset,
                                                                              const int cols, __global float* grad) {
  __local float partial[REDUCE_WG];
  const int l = get_local_id(0);
  const int r = get_group_id(0);
  __global const float* row = m + offset + (size_t)r * cols;
  float sum = 0.0f;
  for (int c = l; c < cols; c += REDUCE_WG) sum += row[c];
  partial[l] = sum;
  barrier(CLK_LOCAL_MEM_FENCE);
  for (int s = REDUCE_WG / 2; s > 0; s >>= 1) {
    if (l < s) partial[l] += partial[l + s];
    barrier(CLK_LOCAL_MEM_FENCE);
  }
  if (l == 0) grad[r] = partial[0];
}
