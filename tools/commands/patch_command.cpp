// patchseg patch MESH --vertex I --out patch.png: one vertex's geodesic patch
// on the mesh (whole and close up) beside its aligned planar map with the grid
// drawn over it; prints what the mapping step did.

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "host/core/error.hpp"
#include "host/descriptors/average_geodesic_distance.hpp"
#include "host/geometry/surface_geometry.hpp"
#include "host/grid_maps/patch_grid_builder.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "host/render/mesh_renderer.hpp"
#include "host/render/png_writer.hpp"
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

const Rgb kSurface{185, 185, 185};
const Rgb kPatchFace{240, 150, 40};
const Rgb kCenterFace{200, 40, 40};
const Rgb kMapFace{250, 210, 150};
const Rgb kFoldedFace{230, 60, 60};
const Rgb kMapEdge{120, 80, 30};
const Rgb kGridLine{60, 90, 200};
const Rgb kEmptyCell{225, 225, 240};
const Rgb kFlowAxis{0, 150, 0};

// The planar map in a square panel: disk, mapped triangles, the R x R grid
// (empty cells shaded) and the +x axis (the flow direction).
RgbImage draw_map(const PlanarMap& map, const GridMaps& grid, int size) {
  RgbImage image(size, size);
  const double extent = 1.35;  // the panel shows [-extent, extent]^2
  auto px = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d((p.x() / extent + 1.0) * 0.5 * size, (1.0 - p.y() / extent) * 0.5 * size);
  };
  const int r = grid.resolution;
  const double s = 1.0 / std::sqrt(2.0), cell = 2.0 * s / r;
  for (int row = 0; row < r; ++row)
    for (int col = 0; col < r; ++col)
      if (grid.cell_vertices[(static_cast<std::size_t>(row) * r + col) * 3] < 0) {
        const Eigen::Vector2d lo(-s + col * cell, s - (row + 1) * cell);
        const Eigen::Vector2d hi = lo + Eigen::Vector2d(cell, cell);
        fill_triangle(image, px(lo), px({hi.x(), lo.y()}), px(hi), kEmptyCell);
        fill_triangle(image, px(lo), px(hi), px({lo.x(), hi.y()}), kEmptyCell);
      }
  for (Eigen::Index f = 0; f < map.faces.rows(); ++f) {
    const Eigen::Vector2d& a = map.uv[map.faces(f, 0)];
    const Eigen::Vector2d& b = map.uv[map.faces(f, 1)];
    const Eigen::Vector2d& c = map.uv[map.faces(f, 2)];
    if (!a.allFinite() || !b.allFinite() || !c.allFinite()) continue;
    const double det = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    fill_triangle(image, px(a), px(b), px(c), det > 0 ? kMapFace : kFoldedFace);
  }
  for (Eigen::Index f = 0; f < map.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d& a = map.uv[map.faces(f, k)];
      const Eigen::Vector2d& b = map.uv[map.faces(f, (k + 1) % 3)];
      if (a.allFinite() && b.allFinite()) draw_line(image, px(a), px(b), kMapEdge);
    }
  for (int i = 0; i <= r; ++i) {
    const double t = -s + i * cell;
    draw_line(image, px({t, -s}), px({t, s}), kGridLine);
    draw_line(image, px({-s, t}), px({s, t}), kGridLine);
  }
  draw_circle(image, px({0, 0}), 0.5 * size / extent, {0, 0, 0});
  for (int w = -1; w <= 1; ++w)
    draw_line(image, px({0, 0}) + Eigen::Vector2d(0, w), px({1.0, 0}) + Eigen::Vector2d(0, w), kFlowAxis);
  return image;
}

void run_patch_command(const PatchCommandArgs& args) {
  const ValidatedMesh loaded = load_mesh(args.mesh);
  const TriangleMesh& mesh = loaded.working;
  if (args.vertex < 0 || args.vertex >= mesh.num_vertices())
    throw Error("--vertex " + std::to_string(args.vertex) + " is not a vertex of " + args.mesh + " (" +
                std::to_string(mesh.num_vertices()) + " vertices)");
  const SurfaceGeometry geometry(mesh);
  const MeshTopology& topology = geometry.topology();
  if (topology.vertex_faces.row_size(args.vertex) == 0)
    throw Error("vertex " + std::to_string(args.vertex) + " belongs to no face");
  const FlowField flow =
      compute_flow_field(geometry, average_geodesic_distance(geometry).distance);

  PatchGridOptions options;
  options.patch.area_divisor = args.m;
  options.harmonic.weights = parse_harmonic_weights(args.weights);
  options.force_polar = args.polar;
  options.grid.resolution = args.resolution;
  PatchGridBuilder builder(mesh, topology, flow, options);
  GridMaps grid = make_empty_grid_maps(1, args.resolution);
  const PatchGridRecord record = builder.build(args.vertex, grid.cell_vertices, grid.cell_weights);
  grid.center_vertex[0] = args.vertex;
  const LocalPatch& patch = builder.patch();

  FaceData<Rgb> colors(mesh.num_faces(), kSurface);
  for (int f : patch.mesh_face) colors[f] = kPatchFace;
  for (const int* f = topology.vertex_faces.row_begin(args.vertex); f != topology.vertex_faces.row_end(args.vertex); ++f)
    colors[*f] = kCenterFace;
  // Look at the patch along the centre's area-weighted normal.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const int* f = topology.vertex_faces.row_begin(args.vertex); f != topology.vertex_faces.row_end(args.vertex); ++f)
    normal += (mesh.vertex(mesh.faces(*f, 1)) - mesh.vertex(mesh.faces(*f, 0)))
                  .cross(mesh.vertex(mesh.faces(*f, 2)) - mesh.vertex(mesh.faces(*f, 0)));
  MeshView view;
  view.direction = normal.norm() > 0 ? Eigen::Vector3d(-normal) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
  MeshRenderOptions render;
  render.width = render.height = args.size;
  const RgbImage whole = render_mesh(mesh, colors, view, render);
  view.focus_center = mesh.vertex(args.vertex);
  view.focus_radius = 1.8 * builder.radius();
  render.wireframe = true;
  const RgbImage close = render_mesh(mesh, colors, view, render);
  const RgbImage planar = draw_map(builder.map(), grid, args.size);

  RgbImage picture(3 * args.size, args.size);
  blit(picture, whole, 0, 0);
  blit(picture, close, args.size, 0);
  blit(picture, planar, 2 * args.size, 0);
  write_png(picture, args.out);

  const nlohmann::json summary = {
      {"mesh", args.mesh},
      {"vertex", args.vertex},
      {"m", args.m},
      {"radius", builder.radius()},
      {"inside_vertices", record.inside_vertices},
      {"patch_faces", record.patch_faces},
      {"disk", record.disk},
      {"boundary_loops", builder.topology().boundary_loops},
      {"euler_characteristic", builder.topology().euler_characteristic()},
      {"map", to_string(record.kind)},
      {"harmonic_flips", record.harmonic_flips},
      {"covered_cells", record.covered_cells},
      {"cells", args.resolution * args.resolution},
      {"flow_direction", record.direction == FlowDirectionSource::kFlow           ? "flow"
                         : record.direction == FlowDirectionSource::kSteepestEdge ? "steepest_edge"
                                                                                  : "first_edge"},
      {"out", args.out}};
  std::cout << summary.dump() << "\n";
}

}  // namespace

void add_patch_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "patch", "Draw one vertex's geodesic patch on the mesh beside its planar map and grid (PNG)");
  auto args = std::make_shared<PatchCommandArgs>();
  cmd->add_option("mesh", args->mesh, "Mesh file (.obj .off .ply .stl)")->required();
  cmd->add_option("--vertex", args->vertex, "Centre vertex of the patch")->required();
  cmd->add_option("--out", args->out, "PNG to write")->capture_default_str();
  cmd->add_option("--m", args->m, "Patch radius divisor: r_p = sqrt(area / m)")->capture_default_str();
  cmd->add_option("--weights", args->weights,
                  "Harmonic map weights: cotan, intrinsic (Delaunay), auto (cotan, intrinsic where it folds)")
      ->check(CLI::IsMember({"auto", "intrinsic", "cotan"}))
      ->capture_default_str();
  cmd->add_flag("--polar", args->polar, "Use the geodesic polar map even for disk patches");
  cmd->add_option("--resolution", args->resolution, "Grid cells per side")->check(CLI::Range(1, 1024))->capture_default_str();
  cmd->add_option("--size", args->size, "Pixel size of each of the three panels")->check(CLI::Range(16, 4096))->capture_default_str();
  cmd->callback([args] { run_patch_command(*args); });
}

}  // namespace patchseg::tools
