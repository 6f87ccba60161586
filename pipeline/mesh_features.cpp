#include "pipeline/mesh_features.hpp"

#include <cmath>
#include <utility>

#include "host/core/file_context.hpp"

namespace patchseg::pipeline {

MeshFeatures mesh_features(const ValidatedMesh& mesh, const ShapeDescriptorOptions& options) {
  MeshFeatures features;
  features.body = extract_body(mesh);
  features.descriptors = naming_file(mesh.path, [&] { return compute_shape_descriptors(features.body.mesh, options); });
  const Eigen::Index channels = features.descriptors.values.cols();
  features.rows = Eigen::MatrixXf::Constant(mesh.input.num_vertices(), channels, std::nanf(""));
  for (std::size_t v = 0; v < features.body.input_vertex.size(); ++v)
    features.rows.row(features.body.input_vertex[v]) = features.descriptors.values.row(static_cast<Eigen::Index>(v));
  return features;
}

}  // namespace patchseg::pipeline
