#pragma once
// The whole surface-mapping step of paper section 3.2 for one vertex at a
// time (geodesic patch, disk test, harmonic or polar map, flow alignment,
// grid), and the one-call driver that does it for every vertex of a mesh in
// parallel, the grid cells found on the host or on the OpenCL device.

#include <memory>

#include "host/core/stage_timings.hpp"
#include "host/geodesic/ich_geodesic.hpp"
#include "host/grid_maps/flow_alignment.hpp"
#include "host/grid_maps/grid_map_builder.hpp"
#include "host/param/harmonic_map.hpp"
#include "host/patch/local_patch.hpp"
#include "host/patch/patch_topology.hpp"

namespace patchseg {

class ClGridCells;

struct PatchGridOptions {
  PatchOptions patch;           // radius r_p = sqrt(area / m)
  HarmonicMapOptions harmonic;  // Laplacian weights of the harmonic map
  // A harmonic map with more than this many folded triangles is replaced by
  // the polar map (0: the map must be one-to-one).
  int max_harmonic_flips = 0;
  // Use the geodesic polar map for every patch, disk or not (an ablation of
  // the harmonic map; off by default as in the paper).
  bool force_polar = false;
  FlowAlignmentOptions alignment;
  GridOptions grid;  // resolution R
  // The geodesics of a patch must reach its outer ring. They are first
  // solved up to r_p + first_reach_edges * (longest edge at the centre); if
  // a patch vertex is then unreached they are solved again up to the bound
  // that always suffices, r_p + the mesh's longest edge. 0 skips the first try.
  double first_reach_edges = 2.0;
};

// What happened to one vertex's patch.
struct PatchGridRecord {
  PatchMapKind kind = PatchMapKind::kNone;
  bool disk = false;             // the patch is a topological disk
  int harmonic_flips = -1;       // folded triangles of the harmonic map; -1 if not tried
  bool harmonic_failed = false;  // the harmonic solve failed (then polar)
  int inside_vertices = 0;       // vertices with d < r_p
  int patch_faces = 0;
  int covered_cells = 0;           // of R x R
  bool geodesics_retried = false;  // the first geodesic reach was too short
  FlowDirectionSource direction = FlowDirectionSource::kFirstEdge;
};

// Seconds one thread spent in the three parts of build(), summed over calls.
struct PatchGridSeconds {
  double patch = 0;  // geodesics, the patch, its disk test
  double map = 0;    // harmonic or polar map, flow alignment
  double grid = 0;   // the grid cells
};

// Reusable per-thread state (geodesic solver, patch and map buffers). Not
// thread-safe: use one per thread.
class PatchGridBuilder {
 public:
  // `mesh`, `topology` and `flow` must outlive the builder. The radius is
  // computed from the mesh area and options.patch.
  PatchGridBuilder(const TriangleMesh& mesh, const MeshTopology& topology, const FlowField& flow,
                   const PatchGridOptions& options);

  // Builds the grid of `vertex` into the R x R x 3 slices (see
  // rasterize_grid_cells). The patch and the aligned map stay available
  // through patch() and map() until the next call. With `seconds`, the time
  // of each part is added to it.
  PatchGridRecord build(int vertex, std::span<std::int32_t> cell_vertices, std::span<float> cell_weights,
                        PatchGridSeconds* seconds = nullptr);
  // The first parts of build() alone: the patch and the aligned map of
  // `vertex` in patch() and map(), their grid cells left to the caller
  // (covered_cells stays 0).
  PatchGridRecord map_patch(int vertex, PatchGridSeconds* seconds = nullptr);

  double radius() const { return radius_; }
  const LocalPatch& patch() const { return patch_; }
  const PlanarMap& map() const { return map_; }
  const PatchTopology& topology() const { return patch_topology_; }

 private:
  const TriangleMesh& mesh_;
  const MeshTopology& topology_;
  const FlowField& flow_;
  PatchGridOptions options_;
  double radius_ = 0.0;
  double full_reach_ = 0.0;
  std::unique_ptr<IchGeodesicSolver> solver_;
  GeodesicResult geodesics_;
  LocalPatch patch_;
  PatchTopology patch_topology_;
  PlanarMap map_;
  std::vector<int> scratch_;
};

// Per-vertex records of compute_grid_maps.
struct PatchGridReport {
  double radius = 0.0;
  VertexData<PatchGridRecord> records;
};

// Grids of every vertex of `mesh` (grid i is centred on vertex i), in
// parallel over vertices with OpenMP, one builder per thread; the result does
// not depend on the number of threads. Isolated vertices get empty grids.
GridMaps compute_grid_maps(const TriangleMesh& mesh, const MeshTopology& topology, const FlowField& flow,
                           const PatchGridOptions& options = {}, PatchGridReport* report = nullptr);
// The grids of vertices first .. first + count - 1 only (grid g centred on
// vertex first + g; report records likewise), for meshes whose grids do not
// fit in memory at once. Throws patchseg::Error on a range outside the mesh.
// With `timings`, the wall time of the parallel loop is split between
// Stage::kPatches, kMaps and kGridMaps in proportion to the threads' time in
// each part.
GridMaps compute_grid_maps(const TriangleMesh& mesh, const MeshTopology& topology, const FlowField& flow,
                           const PatchGridOptions& options, int first, int count, PatchGridReport* report = nullptr,
                           StageTimings* timings = nullptr);
// The same grids with their cells found by `cells` on its OpenCL device
// (bit-equal to the host's): the patches are mapped on the host as above,
// then rasterized in one launch, timed as Stage::kRaster. Throws
// patchseg::Error when `cells` has other grid options than options.grid.
GridMaps compute_grid_maps(const TriangleMesh& mesh, const MeshTopology& topology, const FlowField& flow,
                           const PatchGridOptions& options, int first, int count, ClGridCells& cells,
                           PatchGridReport* report = nullptr, StageTimings* timings = nullptr);

}  // namespace patchseg
