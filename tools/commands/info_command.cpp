// patchseg info MESH [--json]: what the file holds and what validation found.

#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "host/mesh/mesh_stats.hpp"
#include "tools/commands/commands.hpp"

namespace patchseg::tools {
namespace {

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

void print_text(const ValidatedMesh& mesh, const MeshStats& s) {
  std::cout << "file                  " << mesh.path << "\n"
            << "vertices              " << s.vertices << "\n"
            << "faces                 " << s.faces << "\n"
            << "edges                 " << s.edges << "\n"
            << "area                  " << std::setprecision(9) << s.area << "\n"
            << "bounding box          [" << s.bbox_min.transpose() << "] .. [" << s.bbox_max.transpose() << "]\n"
            << "components            " << s.components << "\n"
            << "boundary loops        " << s.boundary_loops << "\n"
            << "Euler characteristic  " << s.euler_characteristic << "\n"
            << "manifold              " << (s.manifold() ? "yes" : "no") << " (" << s.non_manifold_edges
            << " non-manifold edges, " << s.non_manifold_vertices << " non-manifold vertices)\n"
            << "degenerate faces      " << s.degenerate_faces << "\n"
            << "isolated vertices     " << s.isolated_vertices << "\n";
  for (const auto& issue : mesh.issues)
    std::cout << describe(issue) << "\n";
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Print a mesh's size, topology and validation report");
  auto mesh_path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("mesh", *mesh_path, "Mesh file (.obj .off .ply .stl)")->required();
  cmd->add_flag("--json", *json, "Print JSON instead of text");
  cmd->callback([mesh_path, json] {
    const ValidatedMesh mesh = load_mesh(*mesh_path);
    const MeshStats stats = compute_mesh_stats(mesh);
    if (*json)
      std::cout << to_json(mesh, stats).dump(2) << "\n";
    else
      print_text(mesh, stats);
  });
}

}  // namespace patchseg::tools
