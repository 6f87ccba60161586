#pragma once
// The per-vertex shape descriptors of a file's mesh as `patchseg features`
// gives them: computed on the mesh's body (pipeline/body_mesh.hpp: debris and
// vertices in no face left out, unit scale), then laid out with a row per
// vertex of the file.

#include <Eigen/Core>

#include "host/descriptors/shape_descriptors.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "pipeline/body_mesh.hpp"

namespace patchseg::pipeline {

struct MeshFeatures {
  BodyMesh body;
  ShapeDescriptors descriptors;  // #body vertices x C, one row per vertex of body.mesh
  // #V (of the file) x C, row-major, each channel kind normalized as the
  // options say; NaN rows for the vertices the body left out.
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows;
};

// Throws InputError naming mesh.path when the body cannot be extracted or the
// descriptors cannot be computed on it (a degenerate mesh, memory).
MeshFeatures mesh_features(const ValidatedMesh& mesh, const ShapeDescriptorOptions& options = {});

}  // namespace patchseg::pipeline
