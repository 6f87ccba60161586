#pragma once
// Plain C++ reference of the grid rasterizer: the network input of every
// grid, each cell the barycentric interpolation of the descriptors of the
// three vertices under its centre. The OpenCL kernel is tested against it.

#include <span>
#include <vector>

#include "host/raster/grid_map.hpp"

namespace patchseg {

// descriptors: #V by C, row-major (vertex, channel). Returns N x C x R x R,
// row-major (grid, channel, row, column); empty cells are 0. Throws
// patchseg::Error when a cell names a vertex outside [0, #V) or the
// descriptor size is not a multiple of C.
std::vector<float> reference_raster(const GridMaps& maps, std::span<const float> descriptors,
                                    int channels);

}  // namespace patchseg
