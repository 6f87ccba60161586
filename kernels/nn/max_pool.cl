// 2 x 2 max pooling, stride 2: H x W -> floor(H/2) x floor(W/2) (a trailing
// odd row or column is dropped). The argmax is the flat index into x of the
// first maximum in row-major window order (ties keep the earlier element).
// One work-item per output row (oy, plane) with a loop along it.

__kernel void max_pool_2x2_forward(__global const float* x, const int planes,  // N*C
                                   const int height, const int width, __global float* y, __global int* argmax) {
  const int oy = get_global_id(0);
  const int plane = get_global_id(1);
  const int ho = height / 2;
  const int wo = width / 2;
  if (oy >= ho || plane >= planes) return;
  const int out_row = (plane * ho + oy) * wo;
  for (int ox = 0; ox < wo; ++ox) {
    const int base = (plane * height + 2 * oy) * width + 2 * ox;
    int best = base;
    float best_value = x[base];
    const int others[3] = {base + 1, base + width, base + width + 1};
    for (int k = 0; k < 3; ++k) {
      const float v = x[others[k]];
      if (v > best_value) {
        best_value = v;
        best = others[k];
      }
    }
    y[out_row + ox] = best_value;
    argmax[out_row + ox] = best;
  }
}

// dx[j] = dy[o] when j is the argmax of output o's window, else 0. Windows do
// not overlap, so every input element has at most one window: no atomics.
// One work-item per input row (y, plane).
__kernel void max_pool_2x2_backward(__global const float* dy, __global const int* argmax, const int planes,
                                    const int height, const int width, __global float* dx) {
  const int y = get_global_id(0);
  const int plane = get_global_id(1);
  if (y >= height || plane >= planes) return;
  const int ho = height / 2;
  const int wo = width / 2;
  const int row = (plane * height + y) * width;
  for (int x = 0; x < width; ++x) dx[row + x] = 0.0f;
  if (y / 2 >= ho) return;
  const int out_row = (plane * ho + y / 2) * wo;
  for (int ox = 0; ox < wo; ++ox) {
    const int j = argmax[out_row + ox];
    if (j >= row && j < row + width) dx[j] = dy[out_row + ox];
  }
}
