// 2 x 2 max pooling, stride 2: H x W -> floor(H/2) x floor(W/2) (a trailing
// odd row or column is dropped). The argmax is the flat index into x of the
// first maximum in row-major window order (ties keep the earlier element).

__kernel void max_pool_2x2_forward(__global const float* x, const int planes,  // N*C
                                   const int height, const int width,
                                   __global float* y, __global int* argmax) {
  const int i = get_global_id(0);
  const int ho = height / 2;
  const int wo = width / 2;
  if (i >= planes * ho * wo) return;
  const int ox = i % wo;
  const int oy = (i / wo) % ho;
  const int plane = i / (wo * ho);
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
  y[i] = best_value;
  argmax[i] = best;
}

// dx[j] = dy[o] when j is the argmax of output o's window, else 0. Windows do
// not overlap, so every input element has at most one window: no atomics.
__kernel void max_pool_2x2_backward(__global const float* dy, __global const int* argmax,
                                    const int planes, const int height, const int width,
                                    __global float* dx) {
  const int j = get_global_id(0);
  if (j >= planes * height * width) return;
  const int ho = height / 2;
  const int wo = width / 2;
  const int x = j % width;
  const int y = (j / width) % height;
  const int plane = j / (width * height);
  float value = 0.0f;
  if (y / 2 < ho && x / 2 < wo) {
    const int o = (plane * ho + y / 2) * wo + x / 2;
    if (argmax[o] == j) value = dy[o];
  }
  dx[j] = value;
}
