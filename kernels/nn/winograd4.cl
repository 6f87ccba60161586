// Winograd F(4x4, 3x3), the forward pass only: for inference, where no
// backward needs the lowered input (training runs F(2x2, 3x3), winograd.cl).
// Each 4 x 4 output tile comes from the 6 x 6 input tile around it,
//   Y = A^T [ (G g G^T) .* (B^T d B) ] A,
// so a tile costs 36 elementwise products for 16 outputs: 2.25 multiply-adds
// per output pixel and channel pair (F(2x2): 4, im2col: 9), and the lowered
// input holds 2.25 C N H W values (F(2x2): 4). The price is larger transform
// constants (up to 8 and 1/24), hence float errors a few times F(2x2)'s.
//
//   B^T = [4  0 -5  0  1  0;     G = [ 1/4     0     0;     A^T = [1  1  1  1  1  0;
//          0 -4 -4  1  1  0;          -1/6  -1/6  -1/6;            0  1 -1  2 -2  0;
//          0  4 -4 -1  1  0;          -1/6   1/6  -1/6;            0  1  1  4  4  0;
//          0 -2 -1  2  1  0;           1/24  1/12  1/6;            0  1 -1  8 -8  1]
//          0  2 -1 -2  1  0;           1/24 -1/12  1/6;
//          0  4  0 -5  0  1]           0     0     1  ]
//
// Layouts as in winograd.cl with 36 slices (xi = 6 i + j in the 6 x 6 tile),
// each slice `slice` elements after the one before:
//   U  36 x K x C        transformed weights
//   V  36 x C x (N*T)    transformed input tiles, column n*T + ty*(W/4) + tx
//   M  36 x K x (N*T)    their products, T = (H/4)(W/4)
// Tile (ty, tx) covers input rows 4ty-1 .. 4ty+4 and columns 4tx-1 .. 4tx+4
// (0 outside the image) and output rows 4ty .. 4ty+3, columns 4tx .. 4tx+3.

// u = G g for one column (g0, g1, g2) of a 3 x 3 kernel.
inline void winograd4_g(const float g0, const float g1, const float g2, float* u) {
  const float sixth = 1.0f / 6.0f;
  u[0] = 0.25f * g0;
  u[1] = -sixth * (g0 + g1 + g2);
  u[2] = -sixth * (g0 - g1 + g2);
  u[3] = (1.0f / 24.0f) * g0 + (1.0f / 12.0f) * g1 + sixth * g2;
  u[4] = (1.0f / 24.0f) * g0 - (1.0f / 12.0f) * g1 + sixth * g2;
  u[5] = g2;
}

// o = B^T d for one column of 6 values.
inline void winograd4_bt(const float* d, float* o) {
  o[0] = 4.0f * d[0] - 5.0f * d[2] + d[4];
  o[1] = d[3] + d[4] - 4.0f * (d[1] + d[2]);
  o[2] = d[4] - d[3] + 4.0f * (d[1] - d[2]);
  o[3] = d[4] - d[2] + 2.0f * (d[3] - d[1]);
  o[4] = d[4] - d[2] + 2.0f * (d[1] - d[3]);
  o[5] = 4.0f * d[1] - 5.0f * d[3] + d[5];
}

// y = A^T m for one column of 6 values.
inline void winograd4_at(const float* m, float* y) {
  const float sum12 = m[1] + m[2], diff12 = m[1] - m[2];
  const float sum34 = m[3] + m[4], diff34 = m[3] - m[4];
  y[0] = m[0] + sum12 + sum34;
  y[1] = diff12 + 2.0f * diff34;
  y[2] = sum12 + 4.0f * sum34;
  y[3] = diff12 + 8.0f * diff34 + m[5];
}

// U[xi][k][c] = (G g G^T)[xi].
__kernel void winograd4_weight_transform(__global const float* weight,  // K x C x 3 x 3
                                         const int out_channels, const int in_channels, const int slice,
                                         __global float* u) {  // 36 x K x C
  const int c = get_global_id(0);
  const int k = get_global_id(1);
  if (c >= in_channels || k >= out_channels) return;
  __global const float* g = weight + ((size_t)k * in_channels + c) * 9;
  float t[6][3];  // G g
  for (int col = 0; col < 3; ++col) {
    float column[6];
    winograd4_g(g[col], g[3 + col], g[6 + col], column);
    for (int i = 0; i < 6; ++i) t[i][col] = column[i];
  }
  __global float* dst = u + (size_t)k * in_channels + c;
  for (int i = 0; i < 6; ++i) {
    float row[6];
    winograd4_g(t[i][0], t[i][1], t[i][2], row);
    for (int j = 0; j < 6; ++j) dst[(6 * i + j) * (size_t)slice] = row[j];
  }
}

// V[xi][c][n*T + t] = (B^T d B)[xi], one work-item per tile row (ty, c, n).
// B^T acts on each column of a tile alone, so the work-item slides along the
// tile row: each tile transforms its four new columns and reuses the two it
// shares with the tile before. Only the first and last rows and columns of a
// tile row can lie outside the image (H and W are multiples of 4).
__kernel void winograd4_input_transform(__global const float* input,  // N x C x H x W
                                        const int channels, const int height, const int width,
                                        const int columns,  // N*T
                                        const int slice,
                                        __global float* v) {  // 36 x C x (N*T)
  const int ty = get_global_id(0);
  const int c = get_global_id(1);
  const int n = get_global_id(2);
  const int tiles_h = height / 4, tiles_w = width / 4;
  if (ty >= tiles_h) return;
  __global const float* image = input + ((size_t)n * channels + c) * height * width;
  // Rows 4ty-1 .. 4ty+4; the first and last may lie outside the image (read
  // as zeros, their pointers clamped to a row inside).
  const bool top = ty > 0, bottom = ty + 1 < tiles_h;
  __global const float* rows[6];
  rows[1] = image + 4 * ty * width;
  for (int r = 2; r < 5; ++r) rows[r] = rows[r - 1] + width;
  rows[0] = top ? rows[1] - width : rows[1];
  rows[5] = bottom ? rows[4] + width : rows[4];
  __global float* dst = v + (size_t)c * columns + (size_t)n * tiles_h * tiles_w + ty * tiles_w;
  // t[col][i] = (B^T d)[i][col]; columns 0 and 1 come from the tile before
  // (the first tile's column 0 is outside the image).
  float t[6][6];
  for (int i = 0; i < 6; ++i) t[0][i] = 0.0f;
  {
    float d[6];
    for (int r = 0; r < 6; ++r) d[r] = rows[r][0];
    if (!top) d[0] = 0.0f;
    if (!bottom) d[5] = 0.0f;
    winograd4_bt(d, t[1]);
  }
  for (int tx = 0; tx < tiles_w; ++tx) {
    const bool right = tx + 1 < tiles_w;
    for (int col = 2; col < 6; ++col) {
      const bool inside = col < 5 || right;
      // Image columns 4tx+1 .. 4tx+4; column 0 stands in for one past the
      // image, so even a load the compiler hoists stays inside.
      const int x = inside ? 4 * tx - 1 + col : 0;
      float d[6];
      for (int r = 0; r < 6; ++r) d[r] = inside ? rows[r][x] : 0.0f;
      if (!top) d[0] = 0.0f;
      if (!bottom) d[5] = 0.0f;
      winograd4_bt(d, t[col]);
    }
    __global float* out = dst + tx;
    for (int i = 0; i < 6; ++i) {
      const float row[6] = {t[0][i], t[1][i], t[2][i], t[3][i], t[4][i], t[5][i]};
      float o[6];
      winograd4_bt(row, o);
      for (int j = 0; j < 6; ++j) out[(6 * i + j) * (size_t)slice] = o[j];
    }
    for (int i = 0; i < 6; ++i) {
      t[0][i] = t[4][i];
      t[1][i] = t[5][i];
    }
  }
}

// y[n][k][4ty+i][4tx+j] = f(scale[k] * (A^T m A)[i][j] + offset[k]), f the
// ReLU when `relu` is non-zero, else the identity (winograd_output_transform's
// affine map: the bias, or an evaluation-mode batch norm folded in).
__kernel void winograd4_output_transform(__global const float* m,  // 36 x K x (N*T)
                                         __global const float* scale, __global const float* offset, const int relu,
                                         const int channels, const int height, const int width, const int columns,
                                         const int slice,
                                         __global float* output) {  // N x K x H x W
  const int ty = get_global_id(0);
  const int k = get_global_id(1);
  const int n = get_global_id(2);
  const int tiles_h = height / 4, tiles_w = width / 4;
  if (ty >= tiles_h) return;
  __global const float* src = m + (size_t)k * columns + (size_t)n * tiles_h * tiles_w + ty * tiles_w;
  __global float* dst = output + (((size_t)n * channels + k) * height + 4 * ty) * width;
  const float s = scale[k], o = offset[k];
  for (int tx = 0; tx < tiles_w; ++tx) {
    float t[4][6];  // A^T z, column by column
    for (int col = 0; col < 6; ++col) {
      float z[6];
      for (int i = 0; i < 6; ++i) z[i] = src[(6 * i + col) * (size_t)slice + tx];
      float y[4];
      winograd4_at(z, y);
      for (int i = 0; i < 4; ++i) t[i][col] = y[i];
    }
    for (int i = 0; i < 4; ++i) {
      float y[4];
      winograd4_at(t[i], y);
      for (int j = 0; j < 4; ++j) {
        const float value = s * y[j] + o;
        dst[i * width + 4 * tx + j] = relu ? fmax(value, 0.0f) : value;
      }
    }
  }
}
