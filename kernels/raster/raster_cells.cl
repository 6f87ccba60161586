// The grid cells of mapped patches: for each cell centre of each patch's
// R x R grid, the lowest-index mapped triangle containing it and its
// barycentric weights, as host/grid_maps/grid_map_builder.cpp
// (rasterize_grid_cells) computes them, in the same double arithmetic and
// order, so the two agree bit for bit.
//
// The patches of a chunk are in CSR form: patch p's vertices are
// vertex_offsets[p] .. vertex_offsets[p + 1] - 1 (uv: 2 doubles each,
// mesh_vertex: the mesh vertex of each) and its faces face_offsets[p] ..
// face_offsets[p + 1] - 1 (3 indices each into the patch's own vertices).
// One work-item per cell: global size (R*R, patches in the chunk); a cell
// under no triangle gets vertices -1 -1 -1 and weights 0.
#pragma OPENCL FP_CONTRACT OFF
#pragma OPENCL EXTENSION cl_khr_fp64 : enable

__kernel void raster_cells(__global const double* uv,           // patch vertices x 2
                           __global const int* mesh_vertex,     // patch vertices
                           __global const int* faces,           // patch faces x 3
                           __global const int* vertex_offsets,  // patches + 1
                           __global const int* face_offsets,    // patches + 1
                           const int resolution,                // R
                           const double half_side,              // of the grid square in the unit disk
                           const double tolerance,              // GridOptions::inside_tolerance
                           __global int* cell_vertices,         // ... x R*R x 3
                           __global float* cell_weights) {      // patches x R*R x 3
  const int cell_index = get_global_id(0);
  const int p = get_global_id(1);
  const int row = cell_index / resolution, col = cell_index % resolution;
  const double cell = 2.0 * half_side / resolution;
  const double cx = -half_side + (col + 0.5) * cell, cy = half_side - (row + 0.5) * cell;
  const size_t out = ((size_t)p * resolution * resolution + cell_index) * 3;
  __global const double* patch_uv = uv + 2 * (size_t)vertex_offsets[p];
  __global const int* patch_mesh_vertex = mesh_vertex + vertex_offsets[p];
  for (int f = face_offsets[p]; f < face_offsets[p + 1]; ++f) {
    const int i0 = faces[3 * f], i1 = faces[3 * f + 1], i2 = faces[3 * f + 2];
    const double x0 = patch_uv[2 * i0], y0 = patch_uv[2 * i0 + 1];
    const double x1 = patch_uv[2 * i1], y1 = patch_uv[2 * i1 + 1];
    const double x2 = patch_uv[2 * i2], y2 = patch_uv[2 * i2 + 1];
    if (!(isfinite(x0) && isfinite(y0) && isfinite(x1) && isfinite(y1) && isfinite(x2) && isfinite(y2))) continue;
    const double e1x = x1 - x0, e1y = y1 - y0, e2x = x2 - x0, e2y = y2 - y0;
    const double det = e1x * e2y - e1y * e2x;
    if (!(fabs(det) > 0.0)) continue;
    const double qx = cx - x0, qy = cy - y0;
    const double l1 = (qx * e2y - qy * e2x) / det;
    const double l2 = (e1x * qy - e1y * qx) / det;
    const double l0 = 1.0 - l1 - l2;
    if (l0 < -tolerance || l1 < -tolerance || l2 < -tolerance) continue;
    const double w0 = fmax(l0, 0.0), w1 = fmax(l1, 0.0), w2 = fmax(l2, 0.0);
    const double sum = w0 + w1 + w2;
    cell_vertices[out] = patch_mesh_vertex[i0];
    cell_vertices[out + 1] = patch_mesh_vertex[i1];
    cell_vertices[out + 2] = patch_mesh_vertex[i2];
    cell_weights[out] = (float)(w0 / sum);
    cell_weights[out + 1] = (float)(w1 / sum);
    cell_weights[out + 2] = (float)(w2 / sum);
    return;
  }
  cell_vertices[out] = cell_vertices[out + 1] = cell_vertices[out + 2] = -1;
  cell_weights[out] = cell_weights[out + 1] = cell_weights[out + 2] = 0.0f;
}
