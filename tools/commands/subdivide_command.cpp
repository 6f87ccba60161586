// patchseg subdivide --dataset DIR --out OUT [--levels N]: the labelled meshes
// of a dataset split after N Loop subdivisions, as a generic-layout dataset
// (OUT/<split>/<name>.obj with <name>.face.txt): every new triangle lies in
// one old triangle and takes its label, so the ground truth is exact at the
// new resolution. For checking that a model's accuracy holds on finer meshes.
// --remesh RATIO then simplifies each subdivided mesh to RATIO x its input's
// vertex count (quadric edge collapses): the same surface with new
// connectivity, every face labelled by the nearest subdivided face. For
// checking that accuracy holds on another tessellation of the same shapes.
// --stretch A first multiplies each mesh's x, y and z by factors drawn in
// [1 - A, 1 + A] per mesh (from --seed and its name): other body proportions,
// for training-data augmentation (--levels 0 stretches alone).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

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
#include "tools/commands/commands.hpp"

namespace patchseg::tools {
namespace {

struct SubdivideArgs {
  std::string dataset, out, split = "test";
  int levels = 1;
  double remesh_ratio = 0.0;  // 0: keep the subdivided mesh
  double stretch = 0.0;       // 0: keep the proportions
  std::uint64_t seed = 1;
};

void run_subdivide(const SubdivideArgs& a) {
  if (a.levels == 0 && a.remesh_ratio == 0.0 && a.stretch == 0.0) {
    throw Error("subdivide: --levels 0 without --remesh or --stretch would copy the meshes unchanged");
  }
  const DatasetIndex index = index_dataset(a.dataset);
  std::vector<DatasetEntry> entries;
  for (const DatasetEntry& entry : index.entries)
    if (a.split == "all" || to_string(entry.split) == a.split) entries.push_back(entry);
  if (entries.empty()) throw InputError(a.dataset, "no labelled mesh in split '" + a.split + "'");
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
    std::cerr << "subdivide: " << entry.name << " " << truth.mesh.input.num_vertices() << " -> "
              << mesh.num_vertices() << " vertices";
    if (a.stretch > 0.0) std::cerr << ", stretched " << factors.transpose();
    std::cerr << "\n";
  }
  std::cout << "wrote " << entries.size() << " meshes";
  if (a.stretch > 0.0) std::cout << " stretched by up to " << a.stretch;
  if (a.levels > 0) std::cout << " subdivided " << a.levels << "x";
  if (a.remesh_ratio > 0.0) std::cout << " and remeshed to " << a.remesh_ratio << "x their vertices";
  std::cout << " to " << a.out << "\n";
}

}  // namespace

void add_subdivide_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "subdivide", "Loop-subdivide, remesh or stretch a dataset's labelled meshes, labels carried over (generic layout)");
  auto a = std::make_shared<SubdivideArgs>();
  cmd->add_option("--dataset", a->dataset, "Dataset folder (docs/DATASETS.md)")->required();
  cmd->add_option("--out", a->out, "Output dataset folder")->required();
  cmd->add_option("--split", a->split, "Which split")
      ->check(CLI::IsMember({"all", "train", "test"}))
      ->capture_default_str();
  cmd->add_option("--levels", a->levels, "Subdivision steps (each makes 4x the faces)")
      ->check(CLI::Range(0, 5))
      ->capture_default_str();
  cmd->add_option("--remesh", a->remesh_ratio,
                  "Then simplify each mesh to this many times its input's vertex count (new connectivity, "
                  "labels of the nearest subdivided face; 0: keep the subdivided mesh)")
      ->check(CLI::Range(0.0, 64.0))
      ->capture_default_str();
  cmd->add_option("--stretch", a->stretch,
                  "First multiply each mesh's x, y, z by factors in [1 - A, 1 + A], drawn per mesh from "
                  "--seed and its name (training-data augmentation; 0: unchanged)")
      ->check(CLI::Range(0.0, 0.9))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the stretch factors")->capture_default_str();
  cmd->callback([a] { run_subdivide(*a); });
}

}  // namespace patchseg::tools
