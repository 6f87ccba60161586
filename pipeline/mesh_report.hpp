#pragma once
// What a mesh file holds and what validation found (patchseg info), as JSON:
// counts, area, bounding box, components, boundary loops, Euler
// characteristic, manifoldness and every issue found or repaired.

#include <nlohmann/json.hpp>

#include "host/mesh/mesh_stats.hpp"

namespace patchseg::pipeline {

nlohmann::json to_json(const ValidatedMesh& mesh, const MeshStats& stats);

}  // namespace patchseg::pipeline
