// im2col / col2im for k x k convolutions (k odd) with padding (k - 1) / 2
// and any stride over a whole mini-batch: the 1 x 1 and the stride-2 3 x 3
// convolutions of ResNet50's bottlenecks (nn/layers/conv2d.hpp).
//
// The output is Ho x Wo with Ho = (H - 1) / stride + 1 (and Wo alike). col is
// (C*k*k) x (N*Ho*Wo), row-major: row r = c*k*k + ky*k + kx, column
// j = n*Ho*Wo + oy*Wo + ox holds x[n][c][oy*stride + ky - pad][ox*stride + kx - pad]
// (0 outside the image). One work-item per output row (oy, c, n) with loops
// along it, as in im2col.cl.

__kernel void conv2d_im2col(__global const float* input,  // N x C x H x W
                            const int channels, const int height, const int width, const int kernel_size,
                            const int stride, const int out_height, const int out_width,
                            const int columns,      // N*Ho*Wo
                            __global float* col) {  // (C*k*k) x (N*Ho*Wo)
  const int oy = get_global_id(0);
  const int c = get_global_id(1);
  const int n = get_global_id(2);
  if (oy >= out_height) return;
  const int pad = (kernel_size - 1) / 2;
  __global const float* image = input + ((size_t)n * channels + c) * height * width;
  for (int ky = 0; ky < kernel_size; ++ky) {
    const int sy = oy * stride + ky - pad;
    const bool row_inside = sy >= 0 && sy < height;
    for (int kx = 0; kx < kernel_size; ++kx) {
      const int r = (c * kernel_size + ky) * kernel_size + kx;
      __global float* dst = col + (size_t)r * columns + ((size_t)n * out_height + oy) * out_width;
      for (int ox = 0; ox < out_width; ++ox) {
        const int sx = ox * stride + kx - pad;
        dst[ox] = row_inside && sx >= 0 && sx < width ? image[sy * width + sx] : 0.0f;
      }
    }
  }
}

// The adjoint of conv2d_im2col: every input element gathers the column
// entries it was copied to, in the fixed order ky, kx (no atomics,
// deterministic); elements no window reads (stride > k) get 0. One
// work-item per input row (y, c, n).
__kernel void conv2d_col2im(__global const float* col,  // (C*k*k) x (N*Ho*Wo)
                            const int channels, const int height, const int width, const int kernel_size,
                            const int stride, const int out_height, const int out_width,
                            const int columns,             // N*Ho*Wo
                            __global float* input_grad) {  // N x C x H x W
  const int y = get_global_id(0);
  const int c = get_global_id(1);
  const int n = get_global_id(2);
  if (y >= height) return;
  const int pad = (kernel_size - 1) / 2;
  __global float* dst = input_grad + (((size_t)n * channels + c) * height + y) * width;
  for (int x = 0; x < width; ++x) dst[x] = 0.0f;
  for (int ky = 0; ky < kernel_size; ++ky) {
    const int ty = y + pad - ky;  // oy * stride for the output row whose window puts this row at ky
    if (ty < 0 || ty % stride != 0 || ty / stride >= out_height) continue;
    for (int kx = 0; kx < kernel_size; ++kx) {
      const int r = (c * kernel_size + ky) * kernel_size + kx;
      __global const float* src = col + (size_t)r * columns + ((size_t)n * out_height + ty / stride) * out_width;
      for (int x = 0; x < width; ++x) {
        const int tx = x + pad - kx;
        if (tx >= 0 && tx % stride == 0 && tx / stride < out_width) dst[x] += src[tx / stride];
      }
    }
  }
}
