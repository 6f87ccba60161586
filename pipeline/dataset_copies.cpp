#include "pipeline/dataset_copies.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "host/core/error.hpp"
#include "host/dataset/dataset_check.hpp"
#include "host/dataset/dataset_index.hpp"
#include "host/dataset/label_file.hpp"
#include "host/dataset/label_transfer.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "host/mesh/loop_subdivision.hpp"
#include "host/mesh/mesh_simplification.hpp"
#include "host/mesh/mesh_stretch.hpp"
#include "host/mesh/mesh_writer.hpp"

namespace patchseg::pipeline {

int copy_dataset(const DatasetCopyOptions& a, const std::function<void(const MeshCopy&)>& on_mesh) {
  if (a.levels == 0 && a.remesh_ratio == 0.0 && a.stretch == 0.0) {
    throw Error("subdivide: --levels 0 without --remesh or --stretch would copy the meshes unchanged");
  }
  const std::vector<DatasetEntry> entries = split_entries(index_dataset(a.dataset), a.split);
  require_loadable(entries);
  for (const DatasetEntry& entry : entries) {
    const LabeledMesh truth = load_labeled_mesh(entry);
    const Eigen::Vector3d factors = stretch_factors(entry.name, a.stretch, a.seed);
    TriangleMesh mesh = stretch_mesh(truth.mesh.input, factors);
    std::vector<int> labels(truth.face_labels.begin(), truth.face_labels.end());
    for (int level = 0; level < a.levels; ++level) {
      const LoopSubdivision s = loop_subdivide(mesh);
      std::vector<int> child(s.mesh.num_faces());
      for (int f = 0; f < s.mesh.num_faces(); ++f) child[f] = labels[s.parent_face[f]];
      mesh = s.mesh;
      labels = std::move(child);
    }
    if (a.remesh_ratio > 0.0) {
      const int target = std::max(4, static_cast<int>(std::lround(a.remesh_ratio * truth.mesh.input.num_vertices())));
      const TriangleMesh remeshed = simplify_mesh(mesh, target).mesh;
      labels = face_labels_by_nearest_face(mesh, FaceData<int>(labels), remeshed).values();
      mesh = remeshed;
    }
    const std::filesystem::path folder = std::filesystem::path(a.out) / to_string(entry.split);
    std::filesystem::create_directories(folder);
    write_mesh((folder / (entry.name + ".obj")).string(), mesh);
    write_label_file((folder / (entry.name + ".face.txt")).string(), labels);
    if (on_mesh) on_mesh({entry.name, truth.mesh.input.num_vertices(), mesh.num_vertices(), factors});
  }
  return static_cast<int>(entries.size());
}

}  // namespace patchseg::pipeline
