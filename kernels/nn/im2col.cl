// im2col / col2im for 3 x 3 convolutions with padding 1 and stride 1 over a
// whole mini-batch.
//
// col is (C*9) x (N*H*W), row-major: row r = c*9 + ky*3 + kx, column
// j = n*H*W + y*W + x holds x[n][c][y + ky - 1][x + kx - 1] (0 outside the
// image). With the weights as K x (C*9) the forward pass is one GEMM.

__kernel void im2col_3x3(__global const float* input,  // N x C x H x W
                         const int channels, const int height, const int width,
                         const int columns,             // N*H*W
                         __global float* col) {         // (C*9) x (N*H*W)
  const int j = get_global_id(0);
  const int r = get_global_id(1);
  if (j >= columns) return;
  const int hw = height * width;
  const int n = j / hw;
  const int y = (j % hw) / width;
  const int x = j % width;
  const int c = r / 9;
  const int ky = (r % 9) / 3;
  const int kx = r % 3;
  const int sy = y + ky - 1;
  const int sx = x + kx - 1;
  float value = 0.0f;
  if (sy >= 0 && sy < height && sx >= 0 && sx < width) {
    value = input[(((size_t)n * channels + c) * height + sy) * width + sx];
  }
  col[(size_t)r * columns + j] = value;
}

// The adjoint of im2col_3x3: every input element gathers the (up to) 9 column
// entries it was copied to, in the fixed order ky, kx, so no atomics are
// needed and the result is deterministic.
__kernel void col2im_3x3(__global const float* col,   // (C*9) x (N*H*W)
                         const int channels, const int height, const int width,
                         const int columns,            // N*H*W
                         __global float* input_grad) { // N x C x H x W
  const int i = get_global_id(0);
  const int hw = height * width;
  if (i >= columns * channels) return;
  const int x = i % width;
  const int y = (i / width) % height;
  const int c = (i / hw) % channels;
  const int n = i / (hw * channels);
  float sum = 0.0f;
  for (int ky = 0; ky < 3; ++ky) {
    const int ty = y - ky + 1;  // output row whose window puts this pixel at ky
    if (ty < 0 || ty >= height) continue;
    for (int kx = 0; kx < 3; ++kx) {
      const int tx = x - kx + 1;
      if (tx < 0 || tx >= width) continue;
      const int r = c * 9 + ky * 3 + kx;
      sum += col[(size_t)r * columns + (size_t)n * hw + ty * width + tx];
    }
  }
  input_grad[i] = sum;
}
