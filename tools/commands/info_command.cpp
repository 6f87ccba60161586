// patchseg info MESH [--json]: what the file holds and what validation found.

#include <iomanip>
#include <iostream>

#include "host/core/file_context.hpp"
#include "pipeline/mesh_report.hpp"
#include "tools/commands/commands.hpp"

namespace patchseg::tools {
namespace {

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
  for (const auto& issue : mesh.issues) std::cout << describe(issue) << "\n";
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
    const MeshStats stats = naming_file(*mesh_path, [&] { return compute_mesh_stats(mesh); });
    if (*json)
      std::cout << pipeline::to_json(mesh, stats).dump(2) << "\n";
    else
      print_text(mesh, stats);
  });
}

}  // namespace patchseg::tools
