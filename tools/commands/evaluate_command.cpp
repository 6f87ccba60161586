// patchseg evaluate --dataset DIR (--pred DIR | --model FILE) [--json]:
// scores predicted labels (files, or a model segmenting every mesh of the
// split) against a dataset's ground truth (pipeline/evaluation.hpp) and
// prints a table per mesh, the mean, per-class IoU and the confusion matrix.
// --held-out RUN scores only the training meshes the run held out for
// validation, in this dataset or in a copy of it made by `patchseg subdivide`.

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "host/dataset/body_part_label.hpp"
#include "pipeline/evaluation.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/segment_options.hpp"

namespace patchseg::tools {
namespace {

std::string pct(double fraction) {
  if (std::isnan(fraction)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << 100.0 * fraction;
  return out.str();
}

void print_text(const std::vector<MeshScore>& scores, const DatasetScore& s, int skipped) {
  std::size_t width = 4;
  for (const auto& m : scores) width = std::max(width, m.name.size());
  const auto row = [&](const std::string& name, const std::string& faces, const std::string& area,
                       const std::string& face, const std::string& vertex,
                       const std::string& ties) {
    std::cout << std::left << std::setw(static_cast<int>(width) + 2) << name << std::right
              << std::setw(7) << faces << std::setw(10) << area << std::setw(10) << face
              << std::setw(10) << vertex << std::setw(7) << ties << "\n";
  };
  row("mesh", "faces", "area %", "face %", "vertex %", "ties");
  for (const auto& m : scores)
    row(m.name, std::to_string(m.num_faces), pct(m.area_accuracy), pct(m.face_accuracy),
        m.vertex_accuracy ? pct(*m.vertex_accuracy) : "-", std::to_string(m.vote_ties));
  row("mean (" + std::to_string(s.num_meshes) + " meshes)", "", pct(s.mean_area_accuracy),
      pct(s.mean_face_accuracy), s.mean_vertex_accuracy ? pct(*s.mean_vertex_accuracy) : "-", "");
  if (skipped > 0) std::cout << skipped << " meshes without a prediction file were skipped\n";
  std::cout << "\naccuracy (Eq. 5, mean over meshes of area-weighted face accuracy): "
            << pct(s.mean_area_accuracy) << "%\n\nper-class IoU (area-weighted, %)\n";
  for (int c = 0; c < kNumBodyParts; ++c)
    std::cout << "  " << c + 1 << " " << std::left << std::setw(10) << body_part_name(c + 1)
              << std::right << std::setw(8) << pct(s.iou[static_cast<std::size_t>(c)]) << "\n";
  std::cout << "  mean IoU    " << std::setw(8) << pct(s.mean_iou) << "\n";
  std::cout << "\nconfusion (rows true, columns predicted; % of the meshes' total area, each mesh "
               "weighs 1)\n     ";
  for (int c = 1; c <= kNumBodyParts; ++c) std::cout << std::setw(7) << c;
  std::cout << "\n";
  for (int t = 0; t < kNumBodyParts; ++t) {
    std::cout << "  " << t + 1 << "  ";
    for (int p = 0; p < kNumBodyParts; ++p)
      std::cout << std::setw(7)
                << pct(s.confusion.area[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)] /
                       s.num_meshes);
    std::cout << "\n";
  }
}

}  // namespace

void add_evaluate_command(CLI::App& app, const RuntimeSettings& settings) {
  auto* cmd = app.add_subcommand(
      "evaluate",
      "Score predicted labels against a dataset's ground truth (area-weighted accuracy, IoU)");
  auto args = std::make_shared<pipeline::EvaluationOptions>();
  auto json = std::make_shared<bool>(false);
  auto device = std::make_shared<std::string>();
  cmd->add_option("--dataset", args->dataset, "Dataset folder (docs/DATASETS.md)")->required();
  auto* pred = cmd->add_option("--pred", args->pred,
                               "Folder of prediction files <name>.vertex.txt, <name>.face.txt or <name>.txt");
  auto* model = cmd->add_option("--model", args->models,
                                "Segment every mesh with this model instead; repeated, the models' probabilities "
                                "are averaged")
                    ->allow_extra_args(false);
  pred->excludes(model);
  model->excludes(pred);
  cmd->add_option("--device", *device, "OpenCL device for --model: index or name substring");
  add_classification_options(*cmd, args->classification);
  auto* split = cmd->add_option("--split", args->split, "Split to score: test, train or all")
                    ->check(CLI::IsMember({"test", "train", "all"}))
                    ->capture_default_str();
  cmd->add_option("--held-out", args->held_out,
                  "Score only the training meshes that this patchseg train --out folder held out for "
                  "validation (its run.json; the split is then train)")
      ->excludes(split);
  cmd->add_option("--layout", args->layout, "Dataset layout: auto, meshcnn, maron or generic")
      ->check(CLI::IsMember({"auto", "meshcnn", "maron", "generic"}))
      ->capture_default_str();
  cmd->add_option("--labels", args->labels,
                  "Generic layout: ground truth per face or per vertex (auto)")
      ->check(CLI::IsMember({"auto", "face", "vertex"}))
      ->capture_default_str();
  cmd->add_option("--pred-kind", args->pred_kind,
                  "Prediction files per vertex or per face (auto: by name, then line count)")
      ->check(CLI::IsMember({"auto", "vertex", "face"}))
      ->capture_default_str();
  cmd->add_option("--tie-break", args->tie_break,
                  "Faces whose three vertex labels differ, where the majority vote gives the face labels "
                  "(--pred vertex files, --face-vote majority): random (the paper) or confident (needs "
                  "<name>.confidence.txt with --pred)")
      ->check(CLI::IsMember({"random", "confident"}))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the random tie-break")->capture_default_str();
  cmd->add_option(
         "--vertex-rule", args->vertex_rule,
         "MeshCNN layout: how edge labels become vertex ground truth (face-area or edge-length)")
      ->check(CLI::IsMember({"face-area", "edge-length"}))
      ->capture_default_str();
  cmd->add_flag("--allow-missing", args->allow_missing, "Skip meshes without a prediction file");
  cmd->add_flag("--json", *json, "Print JSON instead of text");
  cmd->callback([args, json, device, pred, model, &settings] {
    if (pred->count() == 0 && model->count() == 0) throw CLI::RequiredError("--pred or --model");
    args->device = settings.device_options(*device);
    const pipeline::Evaluation evaluation = pipeline::evaluate(
        *args, [](const std::string& name) { std::cerr << "evaluate: segmenting " << name << "\n"; });
    if (*json)
      std::cout << pipeline::to_json(*args, evaluation).dump(2) << "\n";
    else
      print_text(evaluation.meshes, evaluation.summary, evaluation.skipped);
  });
}

}  // namespace patchseg::tools
