#include "pipeline/mesh_geodesic.hpp"

#include <string>

#include "host/core/error.hpp"
#include "host/core/file_context.hpp"
#include "host/core/message_text.hpp"

namespace patchseg::pipeline {

GeodesicResult mesh_geodesic(const ValidatedMesh& mesh, int source, const GeodesicOptions& options) {
  const int nv = mesh.working.num_vertices();
  if (source < 0 || source >= nv)
    throw UsageError("--source " + std::to_string(source) + " is not a vertex of " + mesh.path + ", which has " +
                     count_of(nv, "vertex", "vertices") + " (numbered 0 to " + std::to_string(nv - 1) + ")");
  return naming_file(mesh.path, [&] { return ich_geodesic(mesh.working, source, options); });
}

}  // namespace patchseg::pipeline
