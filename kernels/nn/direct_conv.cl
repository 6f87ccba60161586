// Direct 3 x 3 convolution, padding 1, stride 1, for CPU devices: no lowered
// input and no GEMM; the forward pass and the input gradient, by one of two
// kernels. direct_conv_forward_rows (rows of a multiple of 16, or of 8 in
// pairs) puts 16 consecutive pixels in the lanes of a float16 (a 512-bit
// register) and holds up to 16 output channels (ROW_CHANNELS): each input
// vector it loads feeds that many independent multiply-adds, and each output
// is a whole vector of a row.
// direct_conv_forward (any size) puts 16 output channels in the lanes and
// holds 8 pixels of the flattened N x H x W index space, so images of 2 x 2
// fill the vector as well as 32 x 32 ones: each weight vector it loads feeds 8
// multiply-adds, each input value is broadcast to the 16 channels.
//
// Layouts:
//   xp  N x C x (H+2) x (W+2)   the input with a zero border (no bounds tests
//                                in the inner loop)
//   wt  C x 9 x Kp              weights, output channel fastest, Kp = K rounded
//                                up to 16 (zeros beyond K)
// (C the input and K the output channels of the convolution run: for the
// input gradient, K and C of the layer swapped.)

#define DIRECT_PIXELS 8
// Output channels a work-item of direct_conv_forward_rows holds (at most 16).
#ifndef ROW_CHANNELS
#define ROW_CHANNELS 16
#endif

// xp[n][c][i][j] = x[n][c][i-1][j-1] inside the image, 0 on the border.
__kernel void direct_conv_pad_input(__global const float* x, const int height, const int width, __global float* xp) {
  const int i = get_global_id(0);      // padded row, 0 .. H+1
  const int plane = get_global_id(1);  // n * C + c
  const int padded_width = width + 2;
  __global float* dst = xp + ((size_t)plane * (height + 2) + i) * padded_width;
  if (i == 0 || i == height + 1) {
    for (int j = 0; j < padded_width; ++j) dst[j] = 0.0f;
    return;
  }
  __global const float* src = x + ((size_t)plane * height + (i - 1)) * width;
  dst[0] = 0.0f;
  for (int j = 0; j < width; ++j) dst[j + 1] = src[j];
  dst[width + 1] = 0.0f;
}

// The weights in the layout above, for the convolution (`adjoint` 0) or for
// its adjoint (non-zero), which maps dY to dx and is itself a 3 x 3
// convolution of dY with K input and C output channels and the taps mirrored:
//   forward  wt[(c*9 + t)*Kp + k] = w[k][c][t]      (0 for k >= K), Kp = `padded`
//   adjoint  wt[(k*9 + t)*Cp + c] = w[k][c][8 - t]  (0 for c >= C), Cp = `padded`
// Work-item (lane = output channel of the convolution run, row = its input channel).
__kernel void direct_conv_weights(__global const float* w, const int out_channels, const int in_channels,
                                  const int padded, const int adjoint, __global float* wt) {
  const int lane = get_global_id(0);
  const int row = get_global_id(1);
  const int lanes = adjoint ? in_channels : out_channels;
  for (int t = 0; t < 9; ++t) {
    float v = 0.0f;
    if (lane < lanes) {
      v = adjoint ? w[((size_t)row * in_channels + lane) * 9 + 8 - t] : w[((size_t)lane * in_channels + row) * 9 + t];
    }
    wt[((size_t)row * 9 + t) * padded + lane] = v;
  }
}

// The 8 multiply-adds of one weight vector w with the 8 pixel values in v.
#define DIRECT_FMA8(v)                \
  a0 = fma((float16)((v).s0), w, a0); \
  a1 = fma((float16)((v).s1), w, a1); \
  a2 = fma((float16)((v).s2), w, a2); \
  a3 = fma((float16)((v).s3), w, a3); \
  a4 = fma((float16)((v).s4), w, a4); \
  a5 = fma((float16)((v).s5), w, a5); \
  a6 = fma((float16)((v).s6), w, a6); \
  a7 = fma((float16)((v).s7), w, a7);

// y[n][k][p] = f(scale[k] * conv(x)[n][k][p] + offset[k]), f the ReLU when
// `relu` is non-zero. Work-item (pixel group of 8, block of 16 channels).
__kernel void direct_conv_forward(__global const float* xp, __global const float* wt, __global const float* scale,
                                  __global const float* offset, const int relu, const int in_channels,
                                  const int out_channels, const int padded_out, const int height, const int width,
                                  const int pixels,  // N*H*W
                                  __global float* y) {
  const int group = get_global_id(0);
  const int block = get_global_id(1);
  if (group * DIRECT_PIXELS >= pixels) return;  // the launch is rounded up to whole work-groups
  const int plane = height * width;
  const int padded_width = width + 2;
  const int padded_plane = (height + 2) * padded_width;
  float16 a0 = 0.0f, a1 = 0.0f, a2 = 0.0f, a3 = 0.0f, a4 = 0.0f, a5 = 0.0f, a6 = 0.0f, a7 = 0.0f;
  __global const float* wc = wt + block * 16;
  // Each pixel's own offset (pixels past the end repeat the last one and
  // are not stored).
  int base[DIRECT_PIXELS];
  for (int q = 0; q < DIRECT_PIXELS; ++q) {
    const int p = min(group * DIRECT_PIXELS + q, pixels - 1);
    const int n = p / plane, r = p - n * plane;
    const int i = r / width, j = r - i * width;
    base[q] = n * in_channels * padded_plane + i * padded_width + j;
  }
  for (int c = 0; c < in_channels; ++c, wc += 9 * padded_out) {
    const int channel = c * padded_plane;
    for (int t = 0; t < 9; ++t) {
      const float16 w = vload16(0, wc + t * padded_out);
      const int shift = channel + (t / 3) * padded_width + t % 3;
      const float8 v = (float8)(xp[base[0] + shift], xp[base[1] + shift], xp[base[2] + shift], xp[base[3] + shift],
                                xp[base[4] + shift], xp[base[5] + shift], xp[base[6] + shift], xp[base[7] + shift]);
      DIRECT_FMA8(v)
    }
  }
  const float16 acc[DIRECT_PIXELS] = {a0, a1, a2, a3, a4, a5, a6, a7};
  const int k0 = block * 16;
  for (int q = 0; q < DIRECT_PIXELS; ++q) {
    const int p = group * DIRECT_PIXELS + q;
    if (p >= pixels) break;
    const int n = p / plane, r = p - n * plane;
    __global float* dst = y + (size_t)n * out_channels * plane + r;
    const float* a = (const float*)&acc[q];
    for (int l = 0; l < 16 && k0 + l < out_channels; ++l) {
      const float v = scale[k0 + l] * a[l] + offset[k0 + l];
      dst[(size_t)(k0 + l) * plane] = relu ? fmax(v, 0.0f) : v;
    }
  }
}

// The multiply-adds of the pixel vector v with the weights of the first
// ROW_CHANNELS of 16 output channels, scalars broadcast to the lanes: wv(l)
// the weight of channel l. The conditions are constants: the channels beyond
// ROW_CHANNELS and their accumulators compile away.
#define ROWS_FMA16(v, wv)                                      \
  if (0 < ROW_CHANNELS) a0 = fma(v, (float16)(wv(0)), a0);     \
  if (1 < ROW_CHANNELS) a1 = fma(v, (float16)(wv(1)), a1);     \
  if (2 < ROW_CHANNELS) a2 = fma(v, (float16)(wv(2)), a2);     \
  if (3 < ROW_CHANNELS) a3 = fma(v, (float16)(wv(3)), a3);     \
  if (4 < ROW_CHANNELS) a4 = fma(v, (float16)(wv(4)), a4);     \
  if (5 < ROW_CHANNELS) a5 = fma(v, (float16)(wv(5)), a5);     \
  if (6 < ROW_CHANNELS) a6 = fma(v, (float16)(wv(6)), a6);     \
  if (7 < ROW_CHANNELS) a7 = fma(v, (float16)(wv(7)), a7);     \
  if (8 < ROW_CHANNELS) a8 = fma(v, (float16)(wv(8)), a8);     \
  if (9 < ROW_CHANNELS) a9 = fma(v, (float16)(wv(9)), a9);     \
  if (10 < ROW_CHANNELS) a10 = fma(v, (float16)(wv(10)), a10); \
  if (11 < ROW_CHANNELS) a11 = fma(v, (float16)(wv(11)), a11); \
  if (12 < ROW_CHANNELS) a12 = fma(v, (float16)(wv(12)), a12); \
  if (13 < ROW_CHANNELS) a13 = fma(v, (float16)(wv(13)), a13); \
  if (14 < ROW_CHANNELS) a14 = fma(v, (float16)(wv(14)), a14); \
  if (15 < ROW_CHANNELS) a15 = fma(v, (float16)(wv(15)), a15);

// The same convolution as direct_conv_forward with pixels in the vector
// lanes: a work-item holds 16 consecutive pixels (a row segment of 16, or two
// rows of 8) of ROW_CHANNELS output channels, one float16 per channel: 16
// where the device has 512-bit registers (AVX-512: the accumulators take half
// of its 32), 6 where a float16 takes two (AVX2: 12 of its 16 registers, the
// pixel vector and a broadcast weight the other 3; the host sets it from the
// native float vector width). Each tap loads
// the 16 input pixels as one vector and broadcasts each channel's weight into
// its multiply-add; the weights are read through a volatile pointer, which
// keeps the compiler from merging the 16 adjacent scalars into a vector load
// that it would then have to shuffle apart. The outputs are whole vectors of
// a channel row. For width % 16 == 0, or width 8 with an even height.
__kernel void direct_conv_forward_rows(__global const float* xp, __global const float* wt, __global const float* scale,
                                       __global const float* offset, const int relu, const int in_channels,
                                       const int out_channels, const int padded_out, const int height, const int width,
                                       const int pixels,  // N*H*W
                                       __global float* y) {
  const int first = get_global_id(0) * 16;
  const int block = get_global_id(1);
  if (first >= pixels) return;  // the launch is rounded up to whole work-groups
  const int plane = height * width;
  const int padded_width = width + 2;
  const int padded_plane = (height + 2) * padded_width;
  const int n = first / plane, r = first - n * plane;
  const int i = r / width, j = r - i * width;
  __global const float* xc = xp + (size_t)n * in_channels * padded_plane + i * padded_width + j;
  __global const volatile float* wc = wt + block * ROW_CHANNELS;
  float16 a0 = 0.0f, a1 = 0.0f, a2 = 0.0f, a3 = 0.0f, a4 = 0.0f, a5 = 0.0f, a6 = 0.0f, a7 = 0.0f;
  float16 a8 = 0.0f, a9 = 0.0f, a10 = 0.0f, a11 = 0.0f, a12 = 0.0f, a13 = 0.0f, a14 = 0.0f, a15 = 0.0f;
  const bool two_rows = width < 16;
  for (int c = 0; c < in_channels; ++c, xc += padded_plane, wc += 9 * padded_out) {
    for (int t = 0; t < 9; ++t) {
      __global const float* src = xc + (t / 3) * padded_width + t % 3;
      const float16 v = two_rows ? (float16)(vload8(0, src), vload8(0, src + padded_width)) : vload16(0, src);
      __global const volatile float* wk = wc + t * padded_out;
#define WEIGHT(l) wk[l]
      ROWS_FMA16(v, WEIGHT)
#undef WEIGHT
    }
  }
  const int k0 = block * ROW_CHANNELS;
  __global float* dst = y + ((size_t)n * out_channels + k0) * plane + r;
#define ROWS_STORE(l)                                                               \
  if ((l) < ROW_CHANNELS && k0 + (l) < out_channels) {                              \
    float16 o = fma(a##l, (float16)(scale[k0 + (l)]), (float16)(offset[k0 + (l)])); \
    vstore16(relu ? fmax(o, 0.0f) : o, 0, dst + (size_t)(l)*plane);                 \
  }
  // clang-format off
  ROWS_STORE(0) ROWS_STORE(1) ROWS_STORE(2) ROWS_STORE(3) ROWS_STORE(4) ROWS_STORE(5) ROWS_STORE(6) ROWS_STORE(7)
  ROWS_STORE(8) ROWS_STORE(9) ROWS_STORE(10) ROWS_STORE(11) ROWS_STORE(12) ROWS_STORE(13) ROWS_STORE(14) ROWS_STORE(15)
  // clang-format on
#undef ROWS_STORE
}

// The weight and bias gradients of a direct layer, in two passes with a fixed
// summation order. dY is first laid out pixel-major, dyt[p][k] (p over N*H*W,
// k padded to Kp with zeros), so that the 16 channels of a pixel are one
// vector load.
__kernel void direct_conv_grad_layout(__global const float* dy, const int channels, const int plane, const int padded,
                                      __global float* dyt) {
  const int p = get_global_id(0);  // n * plane + r
  const int n = p / plane, r = p - n * plane;
  __global const float* src = dy + (size_t)n * channels * plane + r;
  __global float* dst = dyt + (size_t)p * padded;
  for (int k = 0; k < padded; ++k) dst[k] = k < channels ? src[(size_t)k * plane] : 0.0f;
}

// Lanes (output channels) of the weight-gradient accumulators: 16, or 8 where
// the device's vectors hold 8 floats (AVX2: ten float16 accumulators would
// take 20 of its 16 registers).
#ifndef GRAD_LANES
#define GRAD_LANES 16
#endif
#if GRAD_LANES == 16
typedef float16 grad_vector;
#define GRAD_LOAD vload16
#define GRAD_STORE vstore16
#elif GRAD_LANES == 8
typedef float8 grad_vector;
#define GRAD_LOAD vload8
#define GRAD_STORE vstore8
#else
#error "GRAD_LANES must be 16 or 8"
#endif

// Per chunk of `images` consecutive images, input channel c and block of
// GRAD_LANES output channels, the 9 tap sums over the chunk's pixels:
//   partial[chunk][c][t][k] = sum_{n in chunk, p} dY[n][k][p] xp[n][c][p + tap t],
// and for c = 0 the bias sums partial_bias[chunk][k] = sum_{n in chunk, p} dY[n][k][p].
// Work-item (c, chunk * blocks + block).
__kernel void direct_conv_weight_partials(__global const float* xp, __global const float* dyt, const int in_channels,
                                          const int padded, const int height, const int width, const int batch,
                                          const int images, __global float* partial, __global float* partial_bias) {
  const int c = get_global_id(0);
  const int blocks = padded / GRAD_LANES;
  const int chunk = get_global_id(1) / blocks, block = get_global_id(1) - chunk * blocks;
  const int first = chunk * images, last = min(first + images, batch);
  const int padded_width = width + 2;
  const int padded_plane = (height + 2) * padded_width;
  grad_vector g0 = 0.0f, g1 = 0.0f, g2 = 0.0f, g3 = 0.0f, g4 = 0.0f, g5 = 0.0f, g6 = 0.0f, g7 = 0.0f, g8 = 0.0f,
              gb = 0.0f;
  __global const float* d = dyt + (size_t)first * height * width * padded + block * GRAD_LANES;
  for (int n = first; n < last; ++n) {
    for (int i = 0; i < height; ++i) {
      // Volatile: each scalar is broadcast from memory (see direct_conv_forward_rows).
      __global const volatile float* r0 = xp + ((size_t)n * in_channels + c) * padded_plane + i * padded_width;
      __global const volatile float* r1 = r0 + padded_width;
      __global const volatile float* r2 = r1 + padded_width;
      // Two pixels a step: the four input values of each row serve both.
      int j = 0;
      for (; j + 2 <= width; j += 2, d += 2 * padded) {
        const grad_vector v = GRAD_LOAD(0, d), u = GRAD_LOAD(0, d + padded);
        grad_vector x0 = r0[j], x1 = r0[j + 1], x2 = r0[j + 2], x3 = r0[j + 3];
        g0 = fma(x1, u, fma(x0, v, g0));
        g1 = fma(x2, u, fma(x1, v, g1));
        g2 = fma(x3, u, fma(x2, v, g2));
        x0 = r1[j], x1 = r1[j + 1], x2 = r1[j + 2], x3 = r1[j + 3];
        g3 = fma(x1, u, fma(x0, v, g3));
        g4 = fma(x2, u, fma(x1, v, g4));
        g5 = fma(x3, u, fma(x2, v, g5));
        x0 = r2[j], x1 = r2[j + 1], x2 = r2[j + 2], x3 = r2[j + 3];
        g6 = fma(x1, u, fma(x0, v, g6));
        g7 = fma(x2, u, fma(x1, v, g7));
        g8 = fma(x3, u, fma(x2, v, g8));
        gb += v + u;
      }
      for (; j < width; ++j, d += padded) {
        const grad_vector v = GRAD_LOAD(0, d);
        g0 = fma((grad_vector)(r0[j]), v, g0);
        g1 = fma((grad_vector)(r0[j + 1]), v, g1);
        g2 = fma((grad_vector)(r0[j + 2]), v, g2);
        g3 = fma((grad_vector)(r1[j]), v, g3);
        g4 = fma((grad_vector)(r1[j + 1]), v, g4);
        g5 = fma((grad_vector)(r1[j + 2]), v, g5);
        g6 = fma((grad_vector)(r2[j]), v, g6);
        g7 = fma((grad_vector)(r2[j + 1]), v, g7);
        g8 = fma((grad_vector)(r2[j + 2]), v, g8);
        gb += v;
      }
    }
  }
  __global float* dst = partial + ((size_t)chunk * in_channels + c) * 9 * padded + block * GRAD_LANES;
  GRAD_STORE(g0, 0, dst);
  GRAD_STORE(g1, 0, dst + padded);
  GRAD_STORE(g2, 0, dst + 2 * padded);
  GRAD_STORE(g3, 0, dst + 3 * padded);
  GRAD_STORE(g4, 0, dst + 4 * padded);
  GRAD_STORE(g5, 0, dst + 5 * padded);
  GRAD_STORE(g6, 0, dst + 6 * padded);
  GRAD_STORE(g7, 0, dst + 7 * padded);
  GRAD_STORE(g8, 0, dst + 8 * padded);
  if (c == 0) GRAD_STORE(gb, 0, partial_bias + (size_t)chunk * padded + block * GRAD_LANES);
}

// dW[k][c][t] = sum_chunk partial[chunk][c][t][k] and db[k] = sum_chunk
// partial_bias[chunk][k], chunks in order. Work-item (k, c).
__kernel void direct_conv_weight_gradient(__global const float* partial, __global const float* partial_bias,
                                          const int out_channels, const int in_channels, const int padded,
                                          const int chunks, __global float* weight_grad, __global float* bias_grad) {
  const int k = get_global_id(0);
  const int c = get_global_id(1);
  if (k >= out_channels) return;
  for (int t = 0; t < 9; ++t) {
    float sum = 0.0f;
    for (int n = 0; n < chunks; ++n) sum += partial[(((size_t)n * in_channels + c) * 9 + t) * padded + k];
    weight_grad[((size_t)k * in_channels + c) * 9 + t] = sum;
  }
  if (c == 0) {
    float sum = 0.0f;
    for (int n = 0; n < chunks; ++n) sum += partial_bias[(size_t)n * padded + k];
    bias_grad[k] = sum;
  }
}
