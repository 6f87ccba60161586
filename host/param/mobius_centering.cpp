#include "host/param/mobius_centering.hpp"

#include <complex>

#include "host/core/error.hpp"

namespace patchseg {

Eigen::Vector2d mobius_disk_map(const Eigen::Vector2d& z, const Eigen::Vector2d& a) {
  const std::complex<double> zc(z.x(), z.y()), ac(a.x(), a.y());
  const std::complex<double> w = (zc - ac) / (1.0 - std::conj(ac) * zc);
  return {w.real(), w.imag()};
}

void mobius_center(PlanarMap& map, int center) {
  const Eigen::Vector2d a = map.uv[center];
  if (!(a.squaredNorm() < 1.0))
    throw DegenerateMeshError("the planar map of the patch around vertex " + std::to_string(center) +
                              " puts its centre outside the unit disk");
  for (Eigen::Vector2d& z : map.uv)
    if (z.allFinite()) z = mobius_disk_map(z, a);
  map.uv[center] = Eigen::Vector2d::Zero();  // exact, not 1e-17
}

}  // namespace patchseg
