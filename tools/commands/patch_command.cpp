// patchseg patch MESH --vertex I --out patch.png: one vertex's geodesic patch
// on the mesh beside its aligned planar map with the grid drawn over it
// (pipeline/patch_figure.hpp); prints what the mapping step did.

#include <iostream>
#include <memory>

#include "host/core/file_context.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "host/render/png_writer.hpp"
#include "pipeline/patch_figure.hpp"
#include "tools/commands/commands.hpp"

namespace patchseg::tools {
namespace {

struct PatchCommandArgs {
  std::string mesh;
  std::string out = "patch.png";
  int vertex = 0;
  double m = PatchOptions{}.area_divisor;
  std::string weights = "auto";
  bool polar = false;
  int resolution = GridOptions{}.resolution;
  int size = 512;
};

void run_patch_command(const PatchCommandArgs& args) {
  PatchGridOptions options;
  options.patch.area_divisor = args.m;
  options.harmonic.weights = parse_harmonic_weights(args.weights);
  options.force_polar = args.polar;
  options.grid.resolution = args.resolution;
  const ValidatedMesh mesh = load_mesh(args.mesh);
  const pipeline::PatchFigure figure = naming_file(
      args.mesh, [&] { return pipeline::draw_patch_figure(mesh.working, args.vertex, options, args.size); });
  write_png(figure.picture, args.out);
  nlohmann::json summary = {{"mesh", args.mesh}, {"vertex", args.vertex}, {"m", args.m}};
  summary.update(pipeline::describe(figure));
  summary.update({{"cells", args.resolution * args.resolution}, {"out", args.out}});
  std::cout << summary.dump() << "\n";
}

}  // namespace

void add_patch_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("patch", "Draw one vertex's geodesic patch on the mesh beside its planar map and grid (PNG)");
  auto args = std::make_shared<PatchCommandArgs>();
  cmd->add_option("mesh", args->mesh, "Mesh file (.obj .off .ply .stl)")->required();
  cmd->add_option("--vertex", args->vertex, "Centre vertex of the patch")->required();
  cmd->add_option("--out", args->out, "PNG to write")->capture_default_str();
  cmd->add_option("--m", args->m, "Patch radius divisor: r_p = sqrt(area / m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--weights", args->weights,
                  "Harmonic map weights: cotan, intrinsic (Delaunay), auto (cotan, intrinsic where it folds)")
      ->check(CLI::IsMember({"auto", "intrinsic", "cotan"}))
      ->capture_default_str();
  cmd->add_flag("--polar", args->polar, "Use the geodesic polar map even for disk patches");
  cmd->add_option("--resolution", args->resolution, "Grid cells per side")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  cmd->add_option("--size", args->size, "Pixel size of each of the three panels")
      ->check(CLI::Range(16, 4096))
      ->capture_default_str();
  cmd->callback([args] { run_patch_command(*args); });
}

}  // namespace patchseg::tools
