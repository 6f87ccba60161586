#include "pipeline/mesh_report.hpp"

namespace patchseg::pipeline {

nlohmann::json to_json(const ValidatedMesh& mesh, const MeshStats& s) {
  nlohmann::json issues = nlohmann::json::array();
  for (const auto& issue : mesh.issues)
    issues.push_back({{"problem", to_string(issue.problem)},
                      {"severity", to_string(issue.severity)},
                      {"count", issue.count},
                      {"detail", issue.detail}});
  return {{"file", mesh.path},
          {"vertices", s.vertices},
          {"faces", s.faces},
          {"edges", s.edges},
          {"area", s.area},
          {"bbox_min", {s.bbox_min.x(), s.bbox_min.y(), s.bbox_min.z()}},
          {"bbox_max", {s.bbox_max.x(), s.bbox_max.y(), s.bbox_max.z()}},
          {"components", s.components},
          {"boundary_loops", s.boundary_loops},
          {"euler_characteristic", s.euler_characteristic},
          {"manifold", s.manifold()},
          {"non_manifold_edges", s.non_manifold_edges},
          {"non_manifold_vertices", s.non_manifold_vertices},
          {"degenerate_faces", s.degenerate_faces},
          {"isolated_vertices", s.isolated_vertices},
          {"issues", issues}};
}

}  // namespace patchseg::pipeline
