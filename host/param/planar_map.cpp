#include "host/param/planar_map.hpp"

#include <cmath>

namespace patchseg {

const char* to_string(PatchMapKind kind) {
  switch (kind) {
    case PatchMapKind::kNone:
      return "none";
    case PatchMapKind::kHarmonic:
      return "harmonic";
    case PatchMapKind::kPolar:
      return "polar";
  }
  return "unknown";
}

int count_flipped_faces(const VertexData<Eigen::Vector2d>& uv, const Triangles& faces) {
  int flipped = 0;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector2d& a = uv[faces(f, 0)];
    const Eigen::Vector2d& b = uv[faces(f, 1)];
    const Eigen::Vector2d& c = uv[faces(f, 2)];
    if (!a.allFinite() || !b.allFinite() || !c.allFinite()) continue;
    const Eigen::Vector2d e1 = b - a, e2 = c - a;
    if (!(e1.x() * e2.y() - e1.y() * e2.x() > 0.0)) ++flipped;
  }
  return flipped;
}

void rotate_planar_map(PlanarMap& map, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (Eigen::Vector2d& p : map.uv) p = Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y());
}

}  // namespace patchseg
