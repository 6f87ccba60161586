#pragma once
// Everything the network needs from one mesh: the per-vertex descriptor
// matrix and every vertex's grid map (paper section 3.2). The rasterizer
// turns the two into the N x C x R x R input tensor.

#include "host/core/stage_timings.hpp"
#include "host/descriptors/shape_descriptors.hpp"
#include "host/geometry/surface_geometry.hpp"
#include "host/grid_maps/flow_field.hpp"
#include "host/grid_maps/patch_grid_builder.hpp"

namespace patchseg::pipeline {

struct MeshInputOptions {
  ShapeDescriptorOptions descriptors;  // feature set "WCA" by default
  PatchGridOptions grids;              // m, map weights, alignment, resolution
  // Taubin steps on the positions before every input (host/descriptors/
  // position_smoothing.hpp): damps scan noise in the descriptors, the patches
  // and the maps alike; 0 (the default) takes the mesh as given
  // (docs/METHOD.md, "Noise, holes and debris").
  int taubin_steps = 0;
};

struct MeshInputs {
  ShapeDescriptors descriptors;  // #V x C, normalized per kind
  GridMaps grids;                // one grid per vertex, grid i centred on vertex i
  PatchGridReport report;        // per-vertex map kinds and fold counts
};

// Computes the descriptors and the grid maps of `mesh` (a validated working
// mesh). The flow field that orients the grids is solved from the AGD, taken
// from the descriptors when the feature set has it (min-max normalization is
// monotone, so the flow's sources and sinks are the same). With `timings`,
// each step adds its time to its stage (host/core/stage_timings.hpp).
MeshInputs compute_mesh_inputs(const TriangleMesh& mesh, const MeshInputOptions& options = {},
                               StageTimings* timings = nullptr);

// The same in parts, for meshes whose grids do not fit in memory at once:
// the constructor computes the descriptors and the flow field, grids() the
// grid maps of one range of vertices at a time (see compute_grid_maps). The
// topology, corner geometry and Laplace-Beltrami operator are built once
// (one SurfaceGeometry) and shared by all three. The mesh must outlive the
// builder; so must `timings`, which hears the constructor's steps and every
// grids() call.
class MeshInputBuilder {
 public:
  MeshInputBuilder(const TriangleMesh& mesh, const MeshInputOptions& options, StageTimings* timings = nullptr);
  const ShapeDescriptors& descriptors() const { return descriptors_; }
  // What the grids are built on (for a caller building patches itself).
  const TriangleMesh& mesh() const { return mesh_; }
  const MeshTopology& topology() const { return geometry_.topology(); }
  const FlowField& flow() const { return flow_; }
  GridMaps grids(int first, int count, PatchGridReport* report = nullptr) const;
  // The same with the cells found by `cells` on its device (the patches still
  // mapped on the host), bit-equal.
  GridMaps grids(int first, int count, ClGridCells& cells, PatchGridReport* report = nullptr) const;
  // Bytes of the grid maps of one vertex (cell vertices and weights).
  std::size_t grid_bytes() const;

 private:
  TriangleMesh mesh_;  // the mesh, Taubin-smoothed by options.taubin_steps
  MeshInputOptions options_;
  StageTimings* timings_;
  SurfaceGeometry geometry_;  // shared by the descriptors, the flow field and the grids
  ShapeDescriptors descriptors_;
  FlowField flow_;
};

}  // namespace patchseg::pipeline
