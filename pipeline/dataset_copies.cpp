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
namespace {

bool perturbs(const MeshPerturbationOptions& p) {
  return p.noise > 0.0 || p.hole_fraction > 0.0 || p.debris_faces > 0 || p.stray_vertices > 0;
}

// The labels a copy carries: the ground truth, or a clean segmentation's face
// labels from `folder` (one per input triangle).
std::vector<int> source_labels(const LabeledMesh& truth, const std::string& folder) {
  if (folder.empty()) return truth.face_labels.values();
  const std::string path = (std::filesystem::path(folder) / (truth.entry.name + ".face.txt")).string();
  if (!std::filesystem::exists(path)) throw InputError(path, "no face labels for " + truth.entry.name);
  std::vector<int> labels = read_label_file(path);
  if (labels.size() != static_cast<std::size_t>(truth.mesh.input.num_faces()))
    throw InputError(path, std::to_string(labels.size()) + " face labels, but " + truth.entry.mesh_path + " has " +
                               std::to_string(truth.mesh.input.num_faces()) + " triangles");
  return labels;
}

}  // namespace

int copy_dataset(const DatasetCopyOptions& a, const std::function<void(const MeshCopy&)>& on_mesh) {
  if (a.levels == 0 && a.remesh_ratio == 0.0 && a.stretch == 0.0 && !perturbs(a.perturbation) &&
      a.labels_from.empty()) {
    throw UsageError(
        "the copies would equal the meshes and their labels unchanged: give --levels, --remesh or --stretch "
        "(subdivide), --noise, --holes, --debris or --stray-vertices (perturb), or --labels-from");
  }
  const std::vector<DatasetEntry> entries = split_entries(index_dataset(a.dataset), a.split);
  require_loadable(entries);
  if (!a.labels_from.empty())
    for (const DatasetEntry& entry : entries) source_labels(load_labeled_mesh(entry), a.labels_from);
  for (const DatasetEntry& entry : entries) {
    const LabeledMesh truth = load_labeled_mesh(entry);
    const Eigen::Vector3d factors = stretch_factors(entry.name, a.stretch, a.seed);
    TriangleMesh mesh = stretch_mesh(truth.mesh.input, factors);
    std::vector<int> labels = source_labels(truth, a.labels_from);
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
    int debris = 0;
    if (perturbs(a.perturbation)) {
      MeshPerturbation p = perturb_mesh(mesh, a.perturbation, perturbation_seed(entry.name, a.seed));
      std::vector<int> kept(p.source_face.size());
      for (std::size_t f = 0; f < kept.size(); ++f) {
        const int source = p.source_face[f];
        kept[f] = source < 0 ? kUnlabelled : labels[static_cast<std::size_t>(source)];
        debris += source < 0 ? 1 : 0;
      }
      mesh = std::move(p.mesh);
      labels = std::move(kept);
    }
    const std::filesystem::path folder = std::filesystem::path(a.out) / to_string(entry.split);
    std::filesystem::create_directories(folder);
    write_mesh((folder / (entry.name + ".obj")).string(), mesh);
    write_label_file((folder / (entry.name + ".face.txt")).string(), labels);
    if (on_mesh)
      on_mesh({entry.name, truth.mesh.input.num_vertices(), mesh.num_vertices(), truth.mesh.input.num_faces(),
               mesh.num_faces(), debris, factors});
  }
  return static_cast<int>(entries.size());
}

}  // namespace patchseg::pipeline
