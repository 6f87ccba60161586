#include "host/raster/reference_raster.hpp"

#include <algorithm>
#include <string>

#include "host/core/error.hpp"

namespace patchseg {

std::vector<float> reference_raster(const GridMaps& maps, std::span<const float> descriptors, int channels) {
  if (channels <= 0 || descriptors.size() % static_cast<std::size_t>(channels) != 0)
    throw Error("reference rasterizer: descriptor matrix of " + std::to_string(descriptors.size()) +
                " values is not #V x " + std::to_string(channels));
  const long long num_vertices = static_cast<long long>(descriptors.size() / channels);
  const int n = maps.num_grids, r = maps.resolution, c_count = channels;
  const std::size_t cells = maps.cells_per_grid();
  if (maps.cell_vertices.size() != n * cells * 3 || maps.cell_weights.size() != n * cells * 3)
    throw Error("reference rasterizer: GridMaps arrays do not hold N x R x R x 3 entries");
  std::vector<float> out(static_cast<std::size_t>(n) * c_count * cells, 0.0f);
  for (int g = 0; g < n; ++g) {            // grid
    for (int row = 0; row < r; ++row) {    // cell row
      for (int col = 0; col < r; ++col) {  // cell column
        const std::size_t cell = (static_cast<std::size_t>(g) * cells + row * r + col) * 3;
        if (maps.cell_vertices[cell] < 0) continue;  // empty cell stays 0
        for (int k = 0; k < 3; ++k) {
          const long long v = maps.cell_vertices[cell + k];
          if (v < 0 || v >= num_vertices)
            throw Error("reference rasterizer: grid " + std::to_string(g) + " names vertex " + std::to_string(v) +
                        " of " + std::to_string(num_vertices));
        }
        for (int ch = 0; ch < c_count; ++ch) {  // channel
          double value = 0.0;
          for (int k = 0; k < 3; ++k)  // triangle corner
            value += static_cast<double>(maps.cell_weights[cell + k]) *
                     descriptors[static_cast<std::size_t>(maps.cell_vertices[cell + k]) * c_count + ch];
          out[((static_cast<std::size_t>(g) * c_count + ch) * r + row) * r + col] = static_cast<float>(value);
        }
      }
    }
  }
  return out;
}

void mirror_raster_rows(std::span<float> values, int channels, int resolution, const std::vector<std::int32_t>& flags) {
  const std::size_t size = static_cast<std::size_t>(resolution);
  const std::size_t plane = size * size;
  if (values.size() != flags.size() * static_cast<std::size_t>(channels) * plane) {
    throw Error("grid mirroring: " + std::to_string(values.size()) + " values are not " + std::to_string(flags.size()) +
                " grids of " + std::to_string(channels) + " x " + std::to_string(resolution) + " x " +
                std::to_string(resolution));
  }
  for (std::size_t n = 0; n < flags.size(); ++n) {
    if (flags[n] == 0) continue;
    for (std::size_t c = 0; c < static_cast<std::size_t>(channels); ++c) {
      float* grid = values.data() + (n * static_cast<std::size_t>(channels) + c) * plane;
      for (std::size_t row = 0; row < size / 2; ++row) {
        std::swap_ranges(grid + row * size, grid + (row + 1) * size, grid + (size - 1 - row) * size);
      }
    }
  }
}

}  // namespace patchseg
