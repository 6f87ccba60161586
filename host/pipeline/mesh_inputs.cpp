#include "host/pipeline/mesh_inputs.hpp"

#include "host/descriptors/average_geodesic_distance.hpp"
#include "host/param/flow_field.hpp"

namespace patchseg {

MeshInputs compute_mesh_inputs(const TriangleMesh& mesh, const MeshInputOptions& options) {
  MeshInputs inputs;
  inputs.descriptors = compute_shape_descriptors(mesh, options.descriptors);
  const MeshTopology topology = build_topology(mesh);

  VertexData<double> agd(mesh.num_vertices());
  if (FeatureSet::parse(options.descriptors.feature_set).agd) {
    const int column = inputs.descriptors.channel_index("agd");
    for (int v = 0; v < mesh.num_vertices(); ++v) agd[v] = inputs.descriptors.values(v, column);
  } else {
    agd = average_geodesic_distance(mesh, options.descriptors.agd).distance;
  }
  const FlowField flow = compute_flow_field(mesh, topology, agd);
  inputs.grids = compute_grid_maps(mesh, topology, flow, options.grids, &inputs.report);
  return inputs;
}

}  // namespace patchseg
