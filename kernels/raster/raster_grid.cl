// Fills the network input of a batch of grids from per-vertex descriptors.
//
// Each cell of each grid samples one triangle (corners v0 v1 v2, barycentric
// weights w0 w1 w2; v0 = -1 marks an empty cell, whose value is 0):
//   out[g][c][cell] = float((w0 * D[v0][c] + w1 * D[v1][c]) + w2 * D[v2][c])
// accumulated in double where the device has cl_khr_fp64: each float product
// is then exact and the sums run in the order of the host reference
// (host/raster/reference_raster.cpp), so the output is bit-equal to it.
// Without fp64 (or with -DRASTER_FLOAT) the same expression runs in float.
//
// One work-item per cell: global size (cells_per_grid, grids in this chunk);
// it reads the cell's corners and weights once and writes the cell of every
// channel (a work-item per output element read them once per channel and
// spent most of its time on it). Neighbouring work-items write neighbouring
// cells of each channel plane. The chunk's output starts at element out_offset.
#pragma OPENCL FP_CONTRACT OFF

#if defined(cl_khr_fp64) && !defined(RASTER_FLOAT)
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double accum_t;
#else
typedef float accum_t;
#endif

__kernel void raster_grid(__global const float* descriptors,   // #V x C, row-major
                          const int channels,                  // C
                          __global const int* cell_vertices,   // chunk x R*R x 3
                          __global const float* cell_weights,  // chunk x R*R x 3
                          const int cells_per_grid,            // R*R
                          __global float* out,                 // ... x C x R*R
                          const ulong out_offset) {            // first element written
  const int cell = get_global_id(0);
  const int g = get_global_id(1);
  const size_t corner = ((size_t)g * cells_per_grid + cell) * 3;
  const int v0 = cell_vertices[corner];
  __global float* dst = out + out_offset + (size_t)g * channels * cells_per_grid + cell;
  if (v0 < 0) {
    for (int c = 0; c < channels; ++c) dst[(size_t)c * cells_per_grid] = 0.0f;
    return;
  }
  __global const float* d0 = descriptors + (size_t)v0 * channels;
  __global const float* d1 = descriptors + (size_t)cell_vertices[corner + 1] * channels;
  __global const float* d2 = descriptors + (size_t)cell_vertices[corner + 2] * channels;
  const accum_t w0 = cell_weights[corner], w1 = cell_weights[corner + 1], w2 = cell_weights[corner + 2];
  for (int c = 0; c < channels; ++c) {
    accum_t sum = 0;
    sum += w0 * (accum_t)d0[c];
    sum += w1 * (accum_t)d1[c];
    sum += w2 * (accum_t)d2[c];
    dst[(size_t)c * cells_per_grid] = (float)sum;
  }
}
