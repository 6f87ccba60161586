#pragma once
// The per-mesh geometry that several steps read: the mesh's topology, the
// angles, cotangents and mixed areas of its triangle corners, and its
// Laplace-Beltrami operator (cotangent stiffness and mass matrix). The
// descriptors (spectrum, curvatures, AGD), the flow field and the grid maps of
// one mesh all take them from one SurfaceGeometry, so each is built once per
// mesh: lazily, on first use, and once per distinct option set for the corner
// geometry and the operator. (Face areas and normals alone are in
// host/mesh/mesh_geometry.hpp.)

#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "host/geometry/laplace_beltrami.hpp"
#include "host/geometry/triangle_corner_geometry.hpp"
#include "host/mesh/mesh_topology.hpp"

namespace patchseg {

class SurfaceGeometry {
 public:
  // `mesh` must outlive the object; nothing is computed yet.
  explicit SurfaceGeometry(const TriangleMesh& mesh);
  SurfaceGeometry(const SurfaceGeometry&) = delete;
  SurfaceGeometry& operator=(const SurfaceGeometry&) = delete;

  const TriangleMesh& mesh() const { return mesh_; }
  // build_topology(mesh), built on the first call.
  const MeshTopology& topology() const;
  // compute_corner_geometry(mesh, options), built on the first call with
  // these options.
  const TriangleCornerGeometry& corners(const CornerGeometryOptions& options = {}) const;
  // laplace_beltrami(mesh, options) on corners(options.corners), built on the
  // first call with these options.
  const LaplaceBeltrami& laplace_beltrami(const LaplaceBeltramiOptions& options = {}) const;

  // The accessors may be called from several threads; the references they
  // return stay valid for the object's lifetime.
 private:
  const TriangleMesh& mesh_;
  mutable std::recursive_mutex mutex_;
  mutable std::unique_ptr<MeshTopology> topology_;
  mutable std::vector<std::pair<CornerGeometryOptions, std::unique_ptr<TriangleCornerGeometry>>> corners_;
  mutable std::vector<std::pair<LaplaceBeltramiOptions, std::unique_ptr<LaplaceBeltrami>>> operators_;
};

}  // namespace patchseg
