#include "host/render/colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace patchseg {

Rgb viridis(double x) {
  static constexpr std::array<std::array<double, 3>, 5> kStops = {
      {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  x = std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(static_cast<int>(x), 3);
  const double t = x - i;
  Rgb c;
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(std::lround((1 - t) * kStops[i][k] + t * kStops[i + 1][k]));
  return c;
}

}  // namespace patchseg
