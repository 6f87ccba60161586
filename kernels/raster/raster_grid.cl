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
// One work-item per output element: global size (cells_per_grid, channels,
// grids in this chunk); the chunk's output starts at element out_offset.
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
  const int c = get_global_id(1);
  const int g = get_global_id(2);
  const size_t corner = ((size_t)g * cells_per_grid + cell) * 3;
  const int v0 = cell_vertices[corner];
  float value = 0.0f;
  if (v0 >= 0) {
    accum_t sum = 0;
    for (int k = 0; k < 3; ++k) {
      const int v = cell_vertices[corner + k];
      sum += (accum_t)cell_weights[corner + k] * (accum_t)descriptors[(size_t)v * channels + c];
    }
    value = (float)sum;
  }
  out[out_offset + ((size_t)g * channels + c) * cells_per_grid + cell] = value;
}
