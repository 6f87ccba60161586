#pragma once
// Copies of a dataset's labelled meshes at another resolution, tessellation
// or proportion, as a generic-layout dataset (OUT/<split>/<name>.obj with
// <name>.face.txt), the labels carried exactly:
// - Loop subdivision: every new triangle lies in one old triangle and takes
//   its label (a model's accuracy on finer meshes);
// - remeshing: each subdivided mesh simplified to a multiple of its input's
//   vertex count (quadric edge collapses), every face labelled by the nearest
//   subdivided face (the same surface with new connectivity);
// - stretching, first: x, y and z multiplied by factors drawn in
//   [1 - A, 1 + A] per mesh from a seed and its name (other body
//   proportions, for training-data augmentation);
// - the defects of raw scans, last (host/mesh/mesh_perturbation.hpp): noise,
//   holes (a removed face drops its label line) and debris (label 0,
//   unlabelled: scored nowhere).
// The labels carried are the ground truth, or those of a segmentation of the
// clean meshes (`labels_from`), so that scoring the copy measures how far a
// model's labels move under the change rather than their accuracy.

#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Core>

#include "host/mesh/mesh_perturbation.hpp"

namespace patchseg::pipeline {

struct DatasetCopyOptions {
  std::string dataset, out, split = "test";  // split: all, train or test
  int levels = 1;                            // subdivision steps (each makes 4x the faces)
  double remesh_ratio = 0.0;                 // 0: keep the subdivided mesh
  double stretch = 0.0;                      // 0: keep the proportions
  MeshPerturbationOptions perturbation;      // nothing by default
  std::uint64_t seed = 1;                    // of the stretch factors and the perturbations
  // A folder of <name>.face.txt files, one label 1..8 per triangle of each
  // mesh (what `patchseg segment` writes), carried instead of the ground
  // truth; empty: the ground truth.
  std::string labels_from;
};

struct MeshCopy {
  std::string name;
  int input_vertices = 0, vertices = 0;
  int input_faces = 0, faces = 0;
  int debris_faces = 0;  // of `faces`, labelled 0
  Eigen::Vector3d stretch_factors;
};

// Writes the copies; `on_mesh` hears of each. Throws UsageError when the options
// would copy the meshes and their labels unchanged, InputError for a split
// without labelled meshes, a mesh that cannot be read or a `labels_from` file
// that is missing or has another line count than the mesh has triangles
// (all checked before anything is written).
// Returns the number of meshes written.
int copy_dataset(const DatasetCopyOptions& options, const std::function<void(const MeshCopy&)>& on_mesh = {});

}  // namespace patchseg::pipeline
