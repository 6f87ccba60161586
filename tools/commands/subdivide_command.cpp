// patchseg subdivide --dataset DIR --out OUT [--levels N] [--remesh RATIO]
// [--stretch A]: copies of a dataset's labelled meshes, subdivided, remeshed
// or stretched, labels carried over (pipeline/dataset_copies.hpp).

#include <iostream>

#include "pipeline/dataset_copies.hpp"
#include "tools/commands/commands.hpp"

namespace patchseg::tools {
namespace {

void run_subdivide(const pipeline::DatasetCopyOptions& a) {
  const int meshes = pipeline::copy_dataset(a, [&](const pipeline::MeshCopy& copy) {
    std::cerr << "subdivide: " << copy.name << " " << copy.input_vertices << " -> " << copy.vertices << " vertices";
    if (a.stretch > 0.0) std::cerr << ", stretched " << copy.stretch_factors.transpose();
    std::cerr << "\n";
  });
  std::cout << "wrote " << meshes << " meshes";
  if (a.stretch > 0.0) std::cout << " stretched by up to " << a.stretch;
  if (a.levels > 0) std::cout << " subdivided " << a.levels << "x";
  if (a.remesh_ratio > 0.0) std::cout << " and remeshed to " << a.remesh_ratio << "x their vertices";
  std::cout << " to " << a.out << "\n";
}

}  // namespace

void add_subdivide_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "subdivide",
      "Loop-subdivide, remesh or stretch a dataset's labelled meshes, labels carried over (generic layout)");
  auto a = std::make_shared<pipeline::DatasetCopyOptions>();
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
