#include "host/grid_maps/patch_grid_builder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

#include "host/core/error.hpp"
#include "host/grid_maps/cl_grid_cells.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/param/polar_map.hpp"

namespace patchseg {
namespace {

// Adds the time since `since` to `part` and restarts the clock; nothing
// without a `seconds` to add to.
void lap(PatchGridSeconds* seconds, double PatchGridSeconds::*part, std::chrono::steady_clock::time_point& since) {
  if (!seconds) return;
  const auto now = std::chrono::steady_clock::now();
  seconds->*part += std::chrono::duration<double>(now - since).count();
  since = now;
}

}  // namespace

PatchGridBuilder::PatchGridBuilder(const TriangleMesh& mesh, const MeshTopology& topology, const FlowField& flow,
                                   const PatchGridOptions& options)
    : mesh_(mesh), topology_(topology), flow_(flow), options_(options) {
  if (static_cast<int>(flow.potential.size()) != mesh.num_vertices() ||
      static_cast<int>(flow.gradient.size()) != mesh.num_faces())
    throw Error("the patch grids got a flow field of another mesh");
  radius_ = patch_radius(total_area(mesh), options.patch);
  full_reach_ = patch_geodesic_reach(mesh, topology, radius_);
  solver_ = std::make_unique<IchGeodesicSolver>(mesh, topology);
  scratch_.assign(mesh.num_vertices(), -1);
}

PatchGridRecord PatchGridBuilder::build(int vertex, std::span<std::int32_t> cell_vertices,
                                        std::span<float> cell_weights, PatchGridSeconds* seconds) {
  PatchGridRecord record = map_patch(vertex, seconds);
  auto clock = std::chrono::steady_clock::now();
  record.covered_cells = rasterize_grid_cells(map_, patch_.mesh_vertex, options_.grid, cell_vertices, cell_weights);
  lap(seconds, &PatchGridSeconds::grid, clock);
  return record;
}

PatchGridRecord PatchGridBuilder::map_patch(int vertex, PatchGridSeconds* seconds) {
  auto clock = std::chrono::steady_clock::now();
  PatchGridRecord record;
  double longest = 0.0;
  for (const int* w = topology_.vertex_neighbors.row_begin(vertex); w != topology_.vertex_neighbors.row_end(vertex);
       ++w)
    longest = std::max(longest, (mesh_.vertex(*w) - mesh_.vertex(vertex)).norm());
  GeodesicOptions geodesic_options;
  geodesic_options.max_distance = std::min(full_reach_, radius_ + options_.first_reach_edges * longest);
  if (!(options_.first_reach_edges > 0.0)) geodesic_options.max_distance = full_reach_;
  solver_->compute(vertex, geodesic_options, geodesics_);
  extract_patch(mesh_, topology_, geodesics_, radius_, patch_, scratch_);
  const auto all_reached = [&] {
    return std::all_of(patch_.distance.begin(), patch_.distance.end(), [](double d) { return std::isfinite(d); });
  };
  if (geodesic_options.max_distance < full_reach_ && !all_reached()) {
    record.geodesics_retried = true;
    geodesic_options.max_distance = full_reach_;
    solver_->compute(vertex, geodesic_options, geodesics_);
    extract_patch(mesh_, topology_, geodesics_, radius_, patch_, scratch_);
  }
  record.inside_vertices = patch_.num_inside();
  record.patch_faces = patch_.mesh.num_faces();
  patch_topology_ = analyze_patch_topology(patch_.mesh);
  record.disk = patch_topology_.is_disk();
  lap(seconds, &PatchGridSeconds::patch, clock);

  map_.kind = PatchMapKind::kNone;
  map_.faces.resize(0, 3);
  map_.uv.values().clear();
  if (record.patch_faces > 0) {
    bool use_harmonic = false;
    if (record.disk && !options_.force_polar) {
      const bool solved = harmonic_map(patch_.mesh, patch_topology_.loops[0], 0, options_.harmonic, map_);
      record.harmonic_failed = !solved;
      if (solved) record.harmonic_flips = map_.flipped_faces;
      use_harmonic = solved && map_.flipped_faces <= options_.max_harmonic_flips;
    }
    if (!use_harmonic) geodesic_polar_map(patch_, map_);
    record.direction = align_to_flow(patch_, flow_, options_.alignment, map_).direction.source;
  }
  record.kind = map_.kind;
  lap(seconds, &PatchGridSeconds::map, clock);
  return record;
}

GridMaps compute_grid_maps(const TriangleMesh& mesh, const MeshTopology& topology, const FlowField& flow,
                           const PatchGridOptions& options, PatchGridReport* report) {
  return compute_grid_maps(mesh, topology, flow, options, 0, mesh.num_vertices(), report);
}

namespace {

// Maps the patch of every vertex first .. first + count - 1 in parallel, one
// builder per thread, and hands each to finish(g, builder, seconds) for its
// grid; isolated vertices are neither mapped nor finished. With `timings`,
// the loop's wall time is split between Stage::kPatches, kMaps and (when
// finish timed anything) kGridMaps in proportion to the threads' time in each.
template <typename Finish>
VertexData<PatchGridRecord> map_vertex_range(const TriangleMesh& mesh, const MeshTopology& topology,
                                             const FlowField& flow, const PatchGridOptions& options, int first,
                                             int count, StageTimings* timings, Finish finish) {
  if (first < 0 || count < 0 || first > mesh.num_vertices() - count) {
    throw Error("grid maps asked for the vertex range [" + std::to_string(first) + ", " + std::to_string(first) +
                " + " + std::to_string(count) + ") outside the mesh's " + std::to_string(mesh.num_vertices()) +
                " vertices");
  }
  VertexData<PatchGridRecord> records(count);
  std::exception_ptr failure;
  const auto loop_start = std::chrono::steady_clock::now();
  PatchGridSeconds all_threads;
#pragma omp parallel
  {
    PatchGridSeconds thread_seconds;
    PatchGridSeconds* const seconds = timings ? &thread_seconds : nullptr;
    std::unique_ptr<PatchGridBuilder> builder;
    try {
      auto clock = std::chrono::steady_clock::now();
      builder = std::make_unique<PatchGridBuilder>(mesh, topology, flow, options);
      lap(seconds, &PatchGridSeconds::patch, clock);
    } catch (...) {
#pragma omp critical(patchseg_grid_failure)
      if (!failure) failure = std::current_exception();
    }
#pragma omp for schedule(dynamic, 16)
    for (int g = 0; g < count; ++g) {
      if (!builder) continue;
      const int v = first + g;
      if (topology.vertex_faces.row_size(v) == 0) continue;  // isolated: empty grid
      try {
        records[g] = finish(g, *builder, seconds);
      } catch (...) {
#pragma omp critical(patchseg_grid_failure)
        if (!failure) failure = std::current_exception();
      }
    }
#pragma omp critical(patchseg_grid_seconds)
    {
      all_threads.patch += thread_seconds.patch;
      all_threads.map += thread_seconds.map;
      all_threads.grid += thread_seconds.grid;
    }
  }
  if (failure) std::rethrow_exception(failure);
  if (timings) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
    const double busy = all_threads.patch + all_threads.map + all_threads.grid;
    const double scale = busy > 0 ? wall / busy : 0.0;
    timings->add(Stage::kPatches, all_threads.patch * scale);
    timings->add(Stage::kMaps, all_threads.map * scale);
    if (all_threads.grid > 0) timings->add(Stage::kGridMaps, all_threads.grid * scale);
  }
  return records;
}

void keep_report(const TriangleMesh& mesh, const PatchGridOptions& options, VertexData<PatchGridRecord>&& records,
                 PatchGridReport* report) {
  if (!report) return;
  report->radius = patch_radius(total_area(mesh), options.patch);
  report->records = std::move(records);
}

}  // namespace

GridMaps compute_grid_maps(const TriangleMesh& mesh, const MeshTopology& topology, const FlowField& flow,
                           const PatchGridOptions& options, int first, int count, PatchGridReport* report,
                           StageTimings* timings) {
  GridMaps maps = make_empty_grid_maps(std::max(count, 0), options.grid.resolution);
  const std::size_t stride = maps.cells_per_grid() * 3;
  VertexData<PatchGridRecord> records = map_vertex_range(
      mesh, topology, flow, options, first, count, timings,
      [&](int g, PatchGridBuilder& builder, PatchGridSeconds* seconds) {
        return builder.build(first + g, std::span<std::int32_t>(maps.cell_vertices.data() + g * stride, stride),
                             std::span<float>(maps.cell_weights.data() + g * stride, stride), seconds);
      });
  for (int g = 0; g < count; ++g) maps.center_vertex[g] = first + g;
  keep_report(mesh, options, std::move(records), report);
  return maps;
}

GridMaps compute_grid_maps(const TriangleMesh& mesh, const MeshTopology& topology, const FlowField& flow,
                           const PatchGridOptions& options, int first, int count, ClGridCells& cells,
                           PatchGridReport* report, StageTimings* timings) {
  if (cells.options() != options.grid)
    throw Error("the device grid cells have other grid options than the patch grids");
  // Each vertex's map in its own slot (isolated vertices' stay empty), joined
  // in vertex order once the threads are done.
  std::vector<PlanarMap> planar_maps(std::max(count, 0));
  std::vector<VertexData<int>> mesh_vertices(std::max(count, 0));
  VertexData<PatchGridRecord> records =
      map_vertex_range(mesh, topology, flow, options, first, count, timings,
                       [&](int g, PatchGridBuilder& builder, PatchGridSeconds* seconds) {
                         PatchGridRecord record = builder.map_patch(first + g, seconds);
                         planar_maps[g] = builder.map();
                         mesh_vertices[g] = builder.patch().mesh_vertex;
                         return record;
                       });
  const StageTimer timer(timings, Stage::kRaster);
  MappedPatches patches;
  for (int g = 0; g < count; ++g) patches.append(planar_maps[g], mesh_vertices[g]);
  GridMaps maps = cells.rasterize(patches);
  const std::size_t stride = maps.cells_per_grid() * 3;
  for (int g = 0; g < count; ++g) {
    maps.center_vertex[g] = first + g;
    const std::int32_t* corners = maps.cell_vertices.data() + g * stride;
    for (std::size_t c = 0; c < stride; c += 3) records[g].covered_cells += corners[c] >= 0;
  }
  keep_report(mesh, options, std::move(records), report);
  return maps;
}

}  // namespace patchseg
