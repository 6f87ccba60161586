// patchseg subdivide --dataset DIR --out OUT [--levels N] [--remesh RATIO]
// [--stretch A]: copies of a dataset's labelled meshes, subdivided, remeshed
// or stretched, labels carried over (pipeline/dataset_copies.hpp).
// patchseg perturb --dataset DIR --out OUT [--noise S] [--holes F]
// [--debris N] [--stray-vertices M]: copies with the defects of raw scans, by
// the same machinery.

#include <iostream>

#include "host/core/error.hpp"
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

void run_perturb(const pipeline::DatasetCopyOptions& a) {
  const int meshes = pipeline::copy_dataset(a, [&](const pipeline::MeshCopy& copy) {
    std::cerr << "perturb: " << copy.name << " " << copy.input_faces << " -> " << copy.faces << " faces ("
              << copy.debris_faces << " debris), " << copy.input_vertices << " -> " << copy.vertices << " vertices\n";
  });
  const MeshPerturbationOptions& p = a.perturbation;
  std::cout << "wrote " << meshes << " meshes with noise " << p.noise << " of the diagonal ("
            << to_string(p.noise_direction) << "), " << p.hole_fraction << " of the faces removed, " << p.debris_faces
            << " debris faces and " << p.stray_vertices << " stray vertices";
  if (!a.labels_from.empty()) std::cout << ", labels from " << a.labels_from;
  std::cout << " to " << a.out << "\n";
}

// The options every dataset copy has.
void add_copy_options(CLI::App* cmd, pipeline::DatasetCopyOptions& a) {
  cmd->add_option("--dataset", a.dataset, "Dataset folder (docs/DATASETS.md)")->required();
  cmd->add_option("--out", a.out, "Output dataset folder")->required();
  cmd->add_option("--split", a.split, "Which split")
      ->check(CLI::IsMember({"all", "train", "test"}))
      ->capture_default_str();
  cmd->add_option("--seed", a.seed, "Seed of the random draws, mixed with each mesh's name")->capture_default_str();
  cmd->add_option("--labels-from", a.labels_from,
                  "Folder of <name>.face.txt files (what `patchseg segment` writes for the clean meshes) carried "
                  "instead of the ground truth, so that evaluating the copy measures agreement with them");
}

}  // namespace

void add_subdivide_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "subdivide",
      "Loop-subdivide, remesh or stretch a dataset's labelled meshes, labels carried over (generic layout)");
  auto a = std::make_shared<pipeline::DatasetCopyOptions>();
  add_copy_options(cmd, *a);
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
  cmd->callback([a] { run_subdivide(*a); });
}

void add_perturb_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "perturb",
      "Copy a dataset's labelled meshes with the defects of raw scans: noise, holes, debris (generic layout)");
  auto a = std::make_shared<pipeline::DatasetCopyOptions>();
  a->levels = 0;
  MeshPerturbationOptions& p = a->perturbation;
  add_copy_options(cmd, *a);
  cmd->add_option("--noise", p.noise,
                  "Gaussian displacement of every vertex, its sigma a fraction of the bounding-box diagonal")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  cmd->add_option_function<std::string>(
         "--noise-direction",
         [a](const std::string& name) { a->perturbation.noise_direction = parse_noise_direction(name); },
         "normal (along the clean vertex normal, a depth error; default) or isotropic (sigma along each of x, y, z)")
      ->check(CLI::IsMember({"normal", "isotropic"}));
  cmd->add_option("--holes", p.hole_fraction,
                  "Share of the faces removed at random (their label lines too; vertices left in no face stay)")
      ->check(CLI::Range(0.0, 0.99))
      ->capture_default_str();
  cmd->add_option("--debris", p.debris_faces,
                  "Small disconnected triangles scattered in the bounding box, labelled 0 (unlabelled, not scored)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--debris-size", p.debris_size, "Side of a debris triangle, a fraction of the diagonal")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  cmd->add_option("--stray-vertices", p.stray_vertices, "Vertices in no face scattered in the bounding box")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->callback([a] { run_perturb(*a); });
}

}  // namespace patchseg::tools
