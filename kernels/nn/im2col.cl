// im2col / col2im for 3 x 3 convolutions with padding 1 and stride 1 over a
// whole mini-batch.
//
// col is (C*9) x (N*H*W), row-major: row r = c*9 + ky*3 + kx, column
// j = n*H*W + y*W + x holds x[n][c][y + ky - 1][x + kx - 1] (0 outside the
// image). With the weights as K x (C*9) the forward pass is one GEMM.
//
// One work-item per image row (y, c, n) with a loop along x: the loops stay
// sequential and branch-light, which CPU devices run far faster than one
// work-item per element with its index divisions.

__kernel void im2col_3x3(__global const float* input,  // N x C x H x W
                         const int channels, const int height, const int width,
                         const int columns,      // N*H*W
                         __global float* col) {  // (C*9) x (N*H*W)
  const int y = get_global_id(0);
  const int c = get_global_id(1);
  const int n = get_global_id(2);
  if (y >= height) return;
  const int hw = height * width;
  __global const float* image = input + ((size_t)n * channels + c) * hw;
  for (int ky = 0; ky < 3; ++ky) {
    const int sy = y + ky - 1;
    const bool row_inside = sy >= 0 && sy < height;
    for (int kx = 0; kx < 3; ++kx) {
      const int r = c * 9 + ky * 3 + kx;
      __global float* dst = col + (size_t)r * columns + (size_t)n * hw + y * width;
      for (int x = 0; x < width; ++x) {
        const int sx = x + kx - 1;
        dst[x] = row_inside && sx >= 0 && sx < width ? image[sy * width + sx] : 0.0f;
      }
    }
  }
}

// The adjoint of im2col_3x3: every input element gathers the (up to) 9 column
// entries it was copied to, in the fixed order ky, kx, so no atomics are
// needed and the result is deterministic. One work-item per row (y, c, n).
__kernel void col2im_3x3(__global const float* col,  // (C*9) x (N*H*W)
                         const int channels, const int height, const int width,
                         const int columns,             // N*H*W
                         __global float* input_grad) {  // N x C x H x W
  const int y = get_global_id(0);
  const int c = get_global_id(1);
  const int n = get_global_id(2);
  if (y >= height) return;
  const int hw = height * width;
  __global float* dst = input_grad + (((size_t)n * channels + c) * height + y) * width;
  for (int x = 0; x < width; ++x) dst[x] = 0.0f;
  for (int ky = 0; ky < 3; ++ky) {
    const int ty = y - ky + 1;  // output row whose window puts this row at ky
    if (ty < 0 || ty >= height) continue;
    for (int kx = 0; kx < 3; ++kx) {
      const int r = c * 9 + ky * 3 + kx;
      __global const float* src = col + (size_t)r * columns + (size_t)n * hw + ty * width;
      for (int x = 0; x < width; ++x) {
        const int tx = x - kx + 1;
        if (tx >= 0 && tx < width) dst[x] += src[tx];
      }
    }
  }
}
