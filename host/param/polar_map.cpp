#include "host/param/polar_map.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace patchseg {

void geodesic_polar_map(const LocalPatch& patch, PlanarMap& map) {
  const int n = patch.mesh.num_vertices();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  map.kind = PatchMapKind::kPolar;
  map.faces = patch.mesh.faces;
  map.uv.values().assign(n, Eigen::Vector2d(nan, nan));
  const double scale = patch.total_angle > 0.0 ? 2.0 * std::numbers::pi / patch.total_angle : nan;
  for (int v = 0; v < n; ++v) {
    if (v == 0) {
      map.uv[v] = Eigen::Vector2d::Zero();
      continue;
    }
    const double rho = patch.distance[v] / patch.radius;
    const double theta = patch.source_angle[v] * scale;
    if (std::isfinite(rho) && std::isfinite(theta)) map.uv[v] = rho * Eigen::Vector2d(std::cos(theta), std::sin(theta));
  }
  map.flipped_faces = count_flipped_faces(map.uv, map.faces);
}

}  // namespace patchseg
