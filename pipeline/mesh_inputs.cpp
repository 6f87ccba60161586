#include "pipeline/mesh_inputs.hpp"

#include "host/descriptors/average_geodesic_distance.hpp"
#include "host/descriptors/position_smoothing.hpp"
#include "host/mesh/mesh_topology.hpp"

namespace patchseg::pipeline {

namespace {

// The flow field orienting the grids, from the AGD: the descriptors' column
// when the feature set has it (min-max normalization is monotone, so the
// flow's sources and sinks are the same), else computed.
// The flow's stiffness is the descriptors' operator (the same corner options).
FlowField flow_from_agd(const SurfaceGeometry& geometry, const ShapeDescriptors& descriptors,
                        const ShapeDescriptorOptions& options, StageTimings* timings) {
  const StageTimer timer(timings, Stage::kDescriptors);
  const TriangleMesh& mesh = geometry.mesh();
  VertexData<double> agd(mesh.num_vertices());
  if (FeatureSet::parse(options.feature_set).agd) {
    const int column = descriptors.channel_index("agd");
    for (int v = 0; v < mesh.num_vertices(); ++v) agd[v] = descriptors.values(v, column);
  } else {
    agd = average_geodesic_distance(geometry, options.agd).distance;
  }
  return compute_flow_field(geometry, agd, {}, options.spectrum.operator_options);
}

}  // namespace

namespace {

TriangleMesh smoothed_mesh(const TriangleMesh& mesh, int taubin_steps, StageTimings* timings) {
  if (taubin_steps == 0) return mesh;
  const StageTimer timer(timings, Stage::kDescriptors);
  TaubinOptions taubin;
  taubin.steps = taubin_steps;
  TriangleMesh smoothed = mesh;
  smoothed.vertices = taubin_smoothed_positions(mesh, build_topology(mesh), taubin);
  return smoothed;
}

}  // namespace

MeshInputBuilder::MeshInputBuilder(const TriangleMesh& mesh, const MeshInputOptions& options, StageTimings* timings)
    : mesh_(smoothed_mesh(mesh, options.taubin_steps, timings)),
      options_(options),
      timings_(timings),
      geometry_(mesh_),
      descriptors_(compute_shape_descriptors(geometry_, options.descriptors, timings)),
      flow_(flow_from_agd(geometry_, descriptors_, options.descriptors, timings)) {}

GridMaps MeshInputBuilder::grids(int first, int count, PatchGridReport* report) const {
  return compute_grid_maps(mesh_, geometry_.topology(), flow_, options_.grids, first, count, report, timings_);
}

GridMaps MeshInputBuilder::grids(int first, int count, ClGridCells& cells, PatchGridReport* report) const {
  return compute_grid_maps(mesh_, geometry_.topology(), flow_, options_.grids, first, count, cells, report, timings_);
}

std::size_t MeshInputBuilder::grid_bytes() const {
  const std::size_t cells = static_cast<std::size_t>(options_.grids.grid.resolution) * options_.grids.grid.resolution;
  return cells * 3 * (sizeof(std::int32_t) + sizeof(float));
}

MeshInputs compute_mesh_inputs(const TriangleMesh& mesh, const MeshInputOptions& options, StageTimings* timings) {
  const MeshInputBuilder builder(mesh, options, timings);
  MeshInputs inputs;
  inputs.grids = builder.grids(0, mesh.num_vertices(), &inputs.report);
  inputs.descriptors = builder.descriptors();
  return inputs;
}

}  // namespace patchseg::pipeline
