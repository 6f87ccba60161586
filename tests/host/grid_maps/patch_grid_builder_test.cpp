#include <catch2/catch.hpp>

#include <omp.h>

#include "host/core/error.hpp"
#include "host/grid_maps/cl_grid_cells.hpp"
#include "host/grid_maps/patch_grid_builder.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "tests/host/patch/patch_test_support.hpp"
#include "tests/support/cl_test_device.hpp"

using namespace patchseg;
using test::kFloatTolerance;

namespace {

// u = x / width on a plane grid: sources on the left side, sinks on the right.
FlowField x_flow(const SurfaceGeometry& geometry) {
  const TriangleMesh& mesh = geometry.mesh();
  VertexData<double> x(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) x[v] = mesh.vertex(v).x();
  return compute_flow_field(geometry, x);
}

}  // namespace

TEST_CASE("on a plane, polar grids sample the surface at centre + r_p (x, y)", "[raster]") {
  const TriangleMesh mesh = make_plane_grid(16, 16, 1.0, 1.0, 0.3, 12);
  const SurfaceGeometry geometry(mesh);
  const MeshTopology& topology = geometry.topology();
  const FlowField flow = x_flow(geometry);
  PatchGridOptions options;
  options.patch.area_divisor = 60.0;
  options.force_polar = true;
  options.grid.resolution = 12;
  PatchGridReport report;
  const GridMaps maps = compute_grid_maps(mesh, topology, flow, options, &report);
  const double radius = std::sqrt(1.0 / 60.0);
  CHECK(report.radius == Approx(radius));
  const int r = maps.resolution;
  int checked_grids = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    CHECK(maps.center_vertex[v] == v);
    const Eigen::Vector3d c = mesh.vertex(v);
    // Grids whose disk lies inside the plane: geodesics are straight, and the
    // aligned polar map is the plane itself with +x along the flow.
    if (std::min({c.x(), 1.0 - c.x(), c.y(), 1.0 - c.y()}) < radius * 1.05) continue;
    ++checked_grids;
    CHECK(report.records[v].kind == PatchMapKind::kPolar);
    CHECK(report.records[v].direction == FlowDirectionSource::kFlow);
    CHECK(report.records[v].covered_cells == r * r);
    for (int row = 0; row < r; ++row)
      for (int col = 0; col < r; ++col) {
        const std::size_t base = ((static_cast<std::size_t>(v) * r + row) * r + col) * 3;
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) p += maps.cell_weights[base + k] * mesh.vertex(maps.cell_vertices[base + k]);
        const Eigen::Vector2d q = grid_cell_center(r, row, col);
        CHECK((p - (c + radius * Eigen::Vector3d(q.x(), q.y(), 0.0))).norm() < kFloatTolerance);
      }
  }
  CHECK(checked_grids > 20);
}

TEST_CASE("interior planar patches are disks mapped harmonically without folds", "[raster]") {
  const TriangleMesh mesh = make_plane_grid(12, 12, 1.0, 1.0, 0.3, 4);
  const SurfaceGeometry geometry(mesh);
  const MeshTopology& topology = geometry.topology();
  PatchGridOptions options;
  options.patch.area_divisor = 40.0;
  PatchGridReport report;
  compute_grid_maps(mesh, topology, x_flow(geometry), options, &report);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d c = mesh.vertex(v);
    if (std::min({c.x(), 1.0 - c.x(), c.y(), 1.0 - c.y()}) < report.radius * 1.5) continue;
    const PatchGridRecord& rec = report.records[v];
    CHECK(rec.disk);
    CHECK(rec.kind == PatchMapKind::kHarmonic);
    CHECK(rec.harmonic_flips == 0);
  }
}

TEST_CASE("grid maps do not depend on the number of threads", "[raster]") {
  // A bumpy closed surface: disks, non-disks and polar fallbacks all occur.
  TriangleMesh mesh = make_icosphere(1.0, 2);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = mesh.vertex(v);
    mesh.vertices.row(v) = (p * (1.0 + 0.2 * std::sin(5 * p.x()) * std::cos(3 * p.y()))).transpose();
    mesh.vertices(v, 0) *= 1.6;
  }
  const SurfaceGeometry geometry(mesh);
  const MeshTopology& topology = geometry.topology();
  VertexData<double> s(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) s[v] = mesh.vertex(v).x();
  const FlowField flow = compute_flow_field(geometry, s);
  PatchGridOptions options;
  options.patch.area_divisor = 30.0;
  const int saved = omp_get_max_threads();
  std::vector<GridMaps> results;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    results.push_back(compute_grid_maps(mesh, topology, flow, options));
  }
  omp_set_num_threads(saved);
  for (std::size_t i = 1; i < results.size(); ++i) {
    CHECK(results[i].cell_vertices == results[0].cell_vertices);
    CHECK(results[i].cell_weights == results[0].cell_weights);
    CHECK(results[i].center_vertex == results[0].center_vertex);
  }
}

TEST_CASE("grid maps with device cells equal the host's, timed as raster", "[raster][grid_maps][cl]") {
  TriangleMesh mesh = make_icosphere(1.0, 2);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = mesh.vertex(v);
    mesh.vertices.row(v) = (p * (1.0 + 0.2 * std::sin(5 * p.x()) * std::cos(3 * p.y()))).transpose();
  }
  const SurfaceGeometry geometry(mesh);
  VertexData<double> s(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) s[v] = mesh.vertex(v).x();
  const FlowField flow = compute_flow_field(geometry, s);
  PatchGridOptions options;
  options.patch.area_divisor = 30.0;
  options.grid.resolution = GENERATE(32, 11);
  ClGridCells cells(testing::cl_test_device(), options.grid);
  // A range away from vertex 0, of a prime count.
  const int first = 17, count = 101;
  PatchGridReport host_report, device_report;
  StageTimings host_timings, device_timings;
  const GridMaps host =
      compute_grid_maps(mesh, geometry.topology(), flow, options, first, count, &host_report, &host_timings);
  const GridMaps device =
      compute_grid_maps(mesh, geometry.topology(), flow, options, first, count, cells, &device_report, &device_timings);
  CHECK(device.cell_vertices == host.cell_vertices);
  CHECK(device.cell_weights == host.cell_weights);  // bit-equal
  CHECK(device.center_vertex == host.center_vertex);
  CHECK(device.center_vertex.front() == first);
  CHECK(device_report.radius == host_report.radius);
  for (int g = 0; g < count; ++g) {
    CHECK(device_report.records[g].covered_cells == host_report.records[g].covered_cells);
    CHECK(device_report.records[g].kind == host_report.records[g].kind);
  }
  CHECK(host_report.records[0].covered_cells > 0);
  CHECK(host_timings.ran(Stage::kGridMaps));
  CHECK_FALSE(host_timings.ran(Stage::kRaster));
  CHECK(device_timings.ran(Stage::kRaster));
  CHECK_FALSE(device_timings.ran(Stage::kGridMaps));
  CHECK(device_timings.ran(Stage::kMaps));

  PatchGridOptions other = options;
  other.grid.resolution += 1;
  CHECK_THROWS_AS(compute_grid_maps(mesh, geometry.topology(), flow, other, first, count, cells), Error);
}
