#pragma once
// Exact (ICH) geodesic distances from one vertex of a file's validated
// working mesh, as `patchseg geodesic` gives them.

#include "host/geodesic/ich_geodesic.hpp"
#include "host/mesh/mesh_validation.hpp"

namespace patchseg::pipeline {

// Distances in mesh units from vertex `source` (an index of the file's
// vertices), +inf past options.max_distance. Throws UsageError when `source`
// is no vertex of the mesh, InputError naming mesh.path when the geometry
// defeats the propagation.
GeodesicResult mesh_geodesic(const ValidatedMesh& mesh, int source, const GeodesicOptions& options = {});

}  // namespace patchseg::pipeline
