#pragma once
// Plain C++ reference of the grid rasterizer: the network input of every
// grid, each cell the barycentric interpolation of the descriptors of the
// three vertices under its centre. The OpenCL kernel is tested against it.

#include <cstdint>
#include <span>
#include <vector>

#include "host/raster/grid_map.hpp"

namespace patchseg {

// descriptors: #V by C, row-major (vertex, channel). Returns N x C x R x R,
// row-major (grid, channel, row, column); empty cells are 0. Throws
// patchseg::Error when a cell names a vertex outside [0, #V) or the
// descriptor size is not a multiple of C.
std::vector<float> reference_raster(const GridMaps& maps, std::span<const float> descriptors, int channels);

// Mirrors rasterized grids across their flow axis (+x), in place: in every
// channel of grid n with flags[n] != 0, row r swaps with row R - 1 - r.
// `values` holds flags.size() grids of C x R x R; throws patchseg::Error when
// its size disagrees. The reference of nn::GridMirror.
void mirror_raster_rows(std::span<float> values, int channels, int resolution, const std::vector<std::int32_t>& flags);

}  // namespace patchseg
