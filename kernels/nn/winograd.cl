// Winograd F(2x2, 3x3) for 3 x 3 convolutions with padding 1 and stride 1 on
// images of even height and width (Lavin & Gray, "Fast Algorithms for
// Convolutional Neural Networks", 2016). Each 2 x 2 output tile comes from the
// 4 x 4 input tile around it:
//   Y = A^T [ (G g G^T) .* (B^T d B) ] A,
// so the 16 elementwise products of a tile, summed over input channels, become
// 16 GEMMs of K x C by C x (N*T) with T = (H/2)(W/2) tiles per image: 4 multiply-
// adds per output pixel and channel pair instead of im2col's 9.
//
// Layouts (row-major, xi = 4 i + j the position in the 4 x 4 tile):
//   U  16 x K x C        transformed weights
//   V  16 x C x (N*T)    transformed input tiles, column n*T + ty*(W/2) + tx
//   M  16 x K x (N*T)    their products
// Slice xi of each starts at xi * `slice` elements: padded, so that the 16
// streams of a tile do not fall on the same cache sets (unpadded, the slices
// of a batch of 64 at 32 x 32 hold C * 16384 floats, a multiple of 4 KiB, and
// the 16-way conflict made the input transform 2.3 times slower on a Zen CPU).
// Tile (ty, tx) covers input rows 2ty-1 .. 2ty+2 and columns 2tx-1 .. 2tx+2
// (0 outside the image) and output rows 2ty, 2ty+1, columns 2tx, 2tx+1.
//
// The backward kernels are the exact adjoints (transposes) of the forward
// ones: dM = A dY A^T, dg = G^T dU G, dd = B dV B^T summed over the (up to
// four) tiles that overlap at each input pixel, in a fixed order.
//
// Kernels over tiles run one work-item per tile row (ty, channel, n) with a
// loop along tx, like im2col.cl: sequential, branch-light loops for CPU devices.

// U[xi][k][c] = (G g G^T)[xi], G = [1 0 0; 1/2 1/2 1/2; 1/2 -1/2 1/2; 0 0 1].
__kernel void winograd_weight_transform(__global const float* weight,  // K x C x 3 x 3
                                        const int out_channels, const int in_channels, const int slice,
                                        __global float* u) {  // 16 x K x C
  const int c = get_global_id(0);
  const int k = get_global_id(1);
  if (c >= in_channels) return;
  __global const float* g = weight + ((size_t)k * in_channels + c) * 9;
  float t[4][3];  // G g
  for (int col = 0; col < 3; ++col) {
    const float g0 = g[col], g1 = g[3 + col], g2 = g[6 + col];
    t[0][col] = g0;
    t[1][col] = 0.5f * (g0 + g1 + g2);
    t[2][col] = 0.5f * (g0 - g1 + g2);
    t[3][col] = g2;
  }
  __global float* dst = u + (size_t)k * in_channels + c;
  for (int i = 0; i < 4; ++i) {
    const float r0 = t[i][0], r1 = t[i][1], r2 = t[i][2];
    dst[(4 * i + 0) * (size_t)slice] = r0;
    dst[(4 * i + 1) * (size_t)slice] = 0.5f * (r0 + r1 + r2);
    dst[(4 * i + 2) * (size_t)slice] = 0.5f * (r0 - r1 + r2);
    dst[(4 * i + 3) * (size_t)slice] = r2;
  }
}

// dW[k][c] = G^T dU[.][k][c] G, the adjoint of winograd_weight_transform.
__kernel void winograd_weight_gradient(__global const float* du,  // 16 x K x C
                                       const int out_channels, const int in_channels, const int slice,
                                       __global float* weight_grad) {  // K x C x 3 x 3
  const int c = get_global_id(0);
  const int k = get_global_id(1);
  if (c >= in_channels) return;
  __global const float* src = du + (size_t)k * in_channels + c;
  float t[4][3];  // dU G
  for (int i = 0; i < 4; ++i) {
    const float d0 = src[(4 * i + 0) * (size_t)slice], d1 = src[(4 * i + 1) * (size_t)slice];
    const float d2 = src[(4 * i + 2) * (size_t)slice], d3 = src[(4 * i + 3) * (size_t)slice];
    t[i][0] = d0 + 0.5f * (d1 + d2);
    t[i][1] = 0.5f * (d1 - d2);
    t[i][2] = 0.5f * (d1 + d2) + d3;
  }
  __global float* dg = weight_grad + ((size_t)k * in_channels + c) * 9;
  for (int col = 0; col < 3; ++col) {
    dg[col] = t[0][col] + 0.5f * (t[1][col] + t[2][col]);
    dg[3 + col] = 0.5f * (t[1][col] - t[2][col]);
    dg[6 + col] = 0.5f * (t[1][col] + t[2][col]) + t[3][col];
  }
}

// V[xi][c][n*T + t] = (B^T d B)[xi], B^T = [1 0 -1 0; 0 1 1 0; 0 -1 1 0; 0 1 0 -1].
// B^T acts on each column of the tile alone, so the work-item slides along the
// tile row: each tile reads its two new columns, transforms them, and reuses
// the two it shares with the tile before.
__kernel void winograd_input_transform(__global const float* input,  // N x C x H x W
                                       const int channels, const int height, const int width,
                                       const int columns,  // N*T
                                       const int slice,
                                       __global float* v) {  // 16 x C x (N*T)
  const int ty = get_global_id(0);
  const int c = get_global_id(1);
  const int n = get_global_id(2);
  const int tiles_w = width / 2;
  if (ty >= height / 2) return;
  __global const float* image = input + ((size_t)n * channels + c) * height * width;
  // Rows 2ty-1 .. 2ty+2; the first and last may lie outside the image (read
  // as zeros, their pointers clamped to a row inside).
  const bool top = ty > 0, bottom = 2 * ty + 2 < height;
  __global const float* r1 = image + 2 * ty * width;
  __global const float* r2 = r1 + width;
  __global const float* r0 = top ? r1 - width : r1;
  __global const float* r3 = bottom ? r2 + width : r2;
  __global float* dst = v + (size_t)c * columns + (size_t)n * (height / 2) * tiles_w + ty * tiles_w;
  // B^T applied to the tile's columns 0 and 1 (a, b), carried from the tile before;
  // the first tile's column 0 is outside the image.
  float a0 = 0.0f, a1 = 0.0f, a2 = 0.0f, a3 = 0.0f;
  float b0, b1, b2, b3;
  {
    const float d0 = top ? r0[0] : 0.0f, d1 = r1[0], d2 = r2[0], d3 = bottom ? r3[0] : 0.0f;
    b0 = d0 - d2;
    b1 = d1 + d2;
    b2 = d2 - d1;
    b3 = d1 - d3;
  }
  for (int tx = 0; tx < tiles_w; ++tx) {
    const int x = 2 * tx + 1;  // image columns of the tile's columns 2 and 3 (e, f)
    const bool right = x + 1 < width;
    const float d0 = top ? r0[x] : 0.0f, d1 = r1[x], d2 = r2[x], d3 = bottom ? r3[x] : 0.0f;
    const float e0 = d0 - d2, e1 = d1 + d2, e2 = d2 - d1, e3 = d1 - d3;
    const float g0 = top && right ? r0[x + 1] : 0.0f, g1 = right ? r1[x + 1] : 0.0f;
    const float g2 = right ? r2[x + 1] : 0.0f, g3 = bottom && right ? r3[x + 1] : 0.0f;
    const float f0 = g0 - g2, f1 = g1 + g2, f2 = g2 - g1, f3 = g1 - g3;
    // Row i of the tile: B applied along it, to (a_i, b_i, e_i, f_i).
    __global float* out = dst + tx;
    out[0] = a0 - e0;
    out[(size_t)slice] = b0 + e0;
    out[2 * (size_t)slice] = e0 - b0;
    out[3 * (size_t)slice] = b0 - f0;
    out[4 * (size_t)slice] = a1 - e1;
    out[5 * (size_t)slice] = b1 + e1;
    out[6 * (size_t)slice] = e1 - b1;
    out[7 * (size_t)slice] = b1 - f1;
    out[8 * (size_t)slice] = a2 - e2;
    out[9 * (size_t)slice] = b2 + e2;
    out[10 * (size_t)slice] = e2 - b2;
    out[11 * (size_t)slice] = b2 - f2;
    out[12 * (size_t)slice] = a3 - e3;
    out[13 * (size_t)slice] = b3 + e3;
    out[14 * (size_t)slice] = e3 - b3;
    out[15 * (size_t)slice] = b3 - f3;
    a0 = e0;
    a1 = e1;
    a2 = e2;
    a3 = e3;
    b0 = f0;
    b1 = f1;
    b2 = f2;
    b3 = f3;
  }
}

// In place, per tile: dV[.][c][col] -> dd = B dV B^T (the 4 x 4 input-tile
// gradient, still in the 16 x C x (N*T) layout), for winograd_input_gradient.
__kernel void winograd_tile_gradient(__global float* v,  // 16 x C x (N*T)
                                     const int channels, const int tiles_h, const int tiles_w, const int columns,
                                     const int slice) {
  const int ty = get_global_id(0);
  const int c = get_global_id(1);
  const int n = get_global_id(2);
  if (ty >= tiles_h) return;
  __global float* p = v + (size_t)c * columns + (size_t)n * tiles_h * tiles_w + ty * tiles_w;
  for (int tx = 0; tx < tiles_w; ++tx) {
    float z[4][4];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) z[i][j] = p[(4 * i + j) * (size_t)slice + tx];
    float t[4][4];  // B z
    for (int j = 0; j < 4; ++j) {
      t[0][j] = z[0][j];
      t[1][j] = z[1][j] - z[2][j] + z[3][j];
      t[2][j] = z[1][j] + z[2][j] - z[0][j];
      t[3][j] = -z[3][j];
    }
    for (int i = 0; i < 4; ++i) {
      p[(4 * i + 0) * (size_t)slice + tx] = t[i][0];
      p[(4 * i + 1) * (size_t)slice + tx] = t[i][1] - t[i][2] + t[i][3];
      p[(4 * i + 2) * (size_t)slice + tx] = t[i][1] + t[i][2] - t[i][0];
      p[(4 * i + 3) * (size_t)slice + tx] = -t[i][3];
    }
  }
}

// dx[n][c][y][x] = sum over the tiles covering (y, x), rows then columns in
// increasing order, of their dd at the pixel's place in the tile. One
// work-item per image row (y, c, n).
__kernel void winograd_input_gradient(__global const float* dd,  // 16 x C x (N*T)
                                      const int channels, const int height, const int width, const int columns,
                                      const int slice, __global float* input_grad) {
  const int y = get_global_id(0);
  const int c = get_global_id(1);
  const int n = get_global_id(2);
  if (y >= height) return;
  const int tiles_h = height / 2, tiles_w = width / 2;
  __global const float* src = dd + (size_t)c * columns + (size_t)n * tiles_h * tiles_w;
  __global float* dst = input_grad + (((size_t)n * channels + c) * height + y) * width;
  // Tile row ty covers rows 2ty-1 .. 2ty+2: row y lies in ty = (y-1)/2 (rounded
  // down, local row 2 or 3) and ty + 1 (local row 0 or 1), where they exist.
  const int ty_first = max((y - 1) >> 1, 0);
  const int ty_last = min((y + 1) >> 1, tiles_h - 1);
  for (int x = 0; x < width; ++x) {
    const int tx_first = max((x - 1) >> 1, 0);
    const int tx_last = min((x + 1) >> 1, tiles_w - 1);
    float sum = 0.0f;
    for (int ty = ty_first; ty <= ty_last; ++ty)
      for (int tx = tx_first; tx <= tx_last; ++tx) {
        const int xi = 4 * (y + 1 - 2 * ty) + (x + 1 - 2 * tx);
        sum += src[(size_t)xi * slice + ty * tiles_w + tx];
      }
    dst[x] = sum;
  }
}

// y[n][k][2ty+i][2tx+j] = f(scale[k] * (A^T m A)[i][j] + offset[k]) with
// A^T = [1 1 1 0; 0 1 -1 -1] and f the ReLU when `relu` is non-zero, else the
// identity: the bias (scale 1, offset b) or an evaluation-mode batch norm and
// ReLU folded in (conv_bn_eval_affine in conv_layout.cl).
__kernel void winograd_output_transform(__global const float* m,  // 16 x K x (N*T)
                                        __global const float* scale, __global const float* offset, const int relu,
                                        const int channels, const int height, const int width, const int columns,
                                        const int slice,
                                        __global float* output) {  // N x K x H x W
  const int ty = get_global_id(0);
  const int k = get_global_id(1);
  const int n = get_global_id(2);
  const int tiles_w = width / 2;
  if (ty >= height / 2) return;
  __global const float* src = m + (size_t)k * columns + (size_t)n * (height / 2) * tiles_w + ty * tiles_w;
  __global float* dst = output + (((size_t)n * channels + k) * height + 2 * ty) * width;
  const float s = scale[k], o = offset[k];
  for (int tx = 0; tx < tiles_w; ++tx) {
    float z[4][4];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) z[i][j] = src[(4 * i + j) * (size_t)slice + tx];
    float t[2][4];  // A^T z
    for (int j = 0; j < 4; ++j) {
      t[0][j] = z[0][j] + z[1][j] + z[2][j];
      t[1][j] = z[1][j] - z[2][j] - z[3][j];
    }
    for (int i = 0; i < 2; ++i) {
      float y0 = s * (t[i][0] + t[i][1] + t[i][2]) + o;
      float y1 = s * (t[i][1] - t[i][2] - t[i][3]) + o;
      if (relu) {
        y0 = fmax(y0, 0.0f);
        y1 = fmax(y1, 0.0f);
      }
      dst[i * width + 2 * tx] = y0;
      dst[i * width + 2 * tx + 1] = y1;
    }
  }
}

// dM[.][k][n*T + t] = A dY_tile A^T, the adjoint of the output transform
// (scale 1, no ReLU: the training-mode convolution).
__kernel void winograd_output_gradient(__global const float* output_grad,  // N x K x H x W
                                       const int channels, const int height, const int width, const int columns,
                                       const int slice,
                                       __global float* dm) {  // 16 x K x (N*T)
  const int ty = get_global_id(0);
  const int k = get_global_id(1);
  const int n = get_global_id(2);
  const int tiles_w = width / 2;
  if (ty >= height / 2) return;
  __global const float* src = output_grad + (((size_t)n * channels + k) * height + 2 * ty) * width;
  __global float* dst = dm + (size_t)k * columns + (size_t)n * (height / 2) * tiles_w + ty * tiles_w;
  for (int tx = 0; tx < tiles_w; ++tx) {
    float t[2][4];  // dY A^T
    for (int i = 0; i < 2; ++i) {
      const float a = src[i * width + 2 * tx], b = src[i * width + 2 * tx + 1];
      t[i][0] = a;
      t[i][1] = a + b;
      t[i][2] = a - b;
      t[i][3] = -b;
    }
    for (int j = 0; j < 4; ++j) {
      dst[(0 + j) * (size_t)slice + tx] = t[0][j];
      dst[(4 + j) * (size_t)slice + tx] = t[0][j] + t[1][j];
      dst[(8 + j) * (size_t)slice + tx] = t[0][j] - t[1][j];
      dst[(12 + j) * (size_t)slice + tx] = -t[1][j];
    }
  }
}
