// Mirrors flagged grids across their x-axis (the flow direction), in place:
// in every channel of sample n with flags[n] != 0, row r swaps with row
// R - 1 - r. One work item per swapped pair; a middle row (odd R) stays.

__kernel void mirror_rows(__global float* x, __global const int* flags, const int channels, const int size,
                          const int pairs) {
  const int i = get_global_id(0);
  if (i >= pairs) return;
  const int pair_rows = size / 2;
  const int col = i % size;
  const int row = (i / size) % pair_rows;
  const int plane = i / (size * pair_rows);  // sample * channels + channel
  if (flags[plane / channels] == 0) return;
  __global float* grid = x + (size_t)plane * size * size;
  const int a = row * size + col;
  const int b = (size - 1 - row) * size + col;
  const float t = grid[a];
  grid[a] = grid[b];
  grid[b] = t;
}
