#include "pipeline/patch_figure.hpp"

#include <cmath>

#include "host/core/error.hpp"
#include "host/core/message_text.hpp"
#include "host/descriptors/average_geodesic_distance.hpp"
#include "host/geometry/surface_geometry.hpp"
#include "host/render/mesh_renderer.hpp"

namespace patchseg::pipeline {
namespace {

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

}  // namespace

PatchFigure draw_patch_figure(const TriangleMesh& mesh, int vertex, const PatchGridOptions& options, int panel_size) {
  if (vertex < 0 || vertex >= mesh.num_vertices())
    throw UsageError("--vertex " + std::to_string(vertex) + " is not a vertex of the mesh, which has " +
                     count_of(mesh.num_vertices(), "vertex", "vertices") + " (numbered 0 to " +
                     std::to_string(mesh.num_vertices() - 1) + ")");
  const SurfaceGeometry geometry(mesh);
  const MeshTopology& topology = geometry.topology();
  if (topology.vertex_faces.row_size(vertex) == 0)
    throw UsageError("--vertex " + std::to_string(vertex) + " belongs to no face, so it has no patch");
  const FlowField flow = compute_flow_field(geometry, average_geodesic_distance(geometry).distance);

  PatchGridBuilder builder(mesh, topology, flow, options);
  GridMaps grid = make_empty_grid_maps(1, options.grid.resolution);
  const PatchGridRecord record = builder.build(vertex, grid.cell_vertices, grid.cell_weights);
  grid.center_vertex[0] = vertex;
  const LocalPatch& patch = builder.patch();

  FaceData<Rgb> colors(mesh.num_faces(), kSurface);
  for (int f : patch.mesh_face) colors[f] = kPatchFace;
  for (const int* f = topology.vertex_faces.row_begin(vertex); f != topology.vertex_faces.row_end(vertex); ++f)
    colors[*f] = kCenterFace;
  // Look at the patch along the centre's area-weighted normal.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const int* f = topology.vertex_faces.row_begin(vertex); f != topology.vertex_faces.row_end(vertex); ++f)
    normal += (mesh.vertex(mesh.faces(*f, 1)) - mesh.vertex(mesh.faces(*f, 0)))
                  .cross(mesh.vertex(mesh.faces(*f, 2)) - mesh.vertex(mesh.faces(*f, 0)));
  MeshView view;
  view.direction = normal.norm() > 0 ? Eigen::Vector3d(-normal) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
  MeshRenderOptions render;
  render.width = render.height = panel_size;
  const RgbImage whole = render_mesh(mesh, colors, view, render);
  view.focus_center = mesh.vertex(vertex);
  view.focus_radius = 1.8 * builder.radius();
  render.wireframe = true;
  const RgbImage close = render_mesh(mesh, colors, view, render);
  const RgbImage planar = draw_map(builder.map(), grid, panel_size);

  PatchFigure figure;
  figure.picture = RgbImage(3 * panel_size, panel_size);
  blit(figure.picture, whole, 0, 0);
  blit(figure.picture, close, panel_size, 0);
  blit(figure.picture, planar, 2 * panel_size, 0);
  figure.record = record;
  figure.radius = builder.radius();
  figure.boundary_loops = builder.topology().boundary_loops;
  figure.euler_characteristic = builder.topology().euler_characteristic();
  return figure;
}

nlohmann::json describe(const PatchFigure& figure) {
  const PatchGridRecord& record = figure.record;
  return {{"radius", figure.radius},
          {"inside_vertices", record.inside_vertices},
          {"patch_faces", record.patch_faces},
          {"disk", record.disk},
          {"boundary_loops", figure.boundary_loops},
          {"euler_characteristic", figure.euler_characteristic},
          {"map", to_string(record.kind)},
          {"harmonic_flips", record.harmonic_flips},
          {"covered_cells", record.covered_cells},
          {"flow_direction", record.direction == FlowDirectionSource::kFlow           ? "flow"
                             : record.direction == FlowDirectionSource::kSteepestEdge ? "steepest_edge"
                                                                                      : "first_edge"}};
}

}  // namespace patchseg::pipeline
