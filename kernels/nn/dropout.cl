// Inverted dropout with a counter-based random mask, so masks are
// reproducible from (seed, step) and independent of the launch geometry:
//   h = hash((first + i) ^ key), u = (h >> 8) / 2^24 in [0, 1)
//   mask[i] = u >= p ? scale : 0,  scale = 1 / (1 - p),  y = x * mask
// `key` mixes the layer's seed and step on the host (nn/layers/dropout.cpp);
// `first` is the index of x[0] in the step's whole batch (a rank's part of a
// data-parallel batch draws the elements a single process draws there);
// nn/layers/reference/dropout_reference.hpp computes the same bits.

uint dropout_hash(uint x) {  // a 32-bit integer bijection (xor-shift-multiply)
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

__kernel void dropout_forward(__global const float* x, const int n, const uint first, const uint key, const float p,
                              const float scale, __global float* mask, __global float* y) {
  const int i = get_global_id(0);
  if (i >= n) return;
  const uint h = dropout_hash((first + (uint)i) ^ key);
  const float u = (float)(h >> 8) * (1.0f / 16777216.0f);
  const float m = u >= p ? scale : 0.0f;
  mask[i] = m;
  y[i] = x[i] * m;
}

// dx = dy * mask (also used to apply a stored mask).
__kernel void dropout_apply_mask(__global const float* dy, __global const float* mask, const int n,
                                 __global float* dx) {
  const int i = get_global_id(0);
  if (i < n) dx[i] = dy[i] * mask[i];
}
