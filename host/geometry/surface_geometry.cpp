#include "host/geometry/surface_geometry.hpp"

namespace patchseg {

SurfaceGeometry::SurfaceGeometry(const TriangleMesh& mesh) : mesh_(mesh) {}

const MeshTopology& SurfaceGeometry::topology() const {
  const std::lock_guard lock(mutex_);
  if (!topology_) topology_ = std::make_unique<MeshTopology>(build_topology(mesh_));
  return *topology_;
}

const TriangleCornerGeometry& SurfaceGeometry::corners(const CornerGeometryOptions& options) const {
  const std::lock_guard lock(mutex_);
  for (const auto& [key, value] : corners_)
    if (key == options) return *value;
  corners_.emplace_back(options, std::make_unique<TriangleCornerGeometry>(compute_corner_geometry(mesh_, options)));
  return *corners_.back().second;
}

const LaplaceBeltrami& SurfaceGeometry::laplace_beltrami(const LaplaceBeltramiOptions& options) const {
  const std::lock_guard lock(mutex_);
  for (const auto& [key, value] : operators_)
    if (key == options) return *value;
  const TriangleCornerGeometry& geometry = corners(options.corners);
  operators_.emplace_back(options,
                          std::make_unique<LaplaceBeltrami>(patchseg::laplace_beltrami(mesh_, geometry, options)));
  return *operators_.back().second;
}

}  // namespace patchseg
