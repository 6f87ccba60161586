// patchseg evaluate --dataset DIR (--pred DIR | --model FILE) [--json]:
// scores predicted labels (files, or a model segmenting every mesh of the
// split) against a dataset's ground truth with the paper's area-weighted
// accuracy (Eq. 5) and prints a table per mesh, the mean, per-class IoU and
// the confusion matrix. The scoring itself is host/eval/segmentation_score.hpp.
// --held-out RUN scores only the training meshes the run held out for
// validation (RUN/run.json), in this dataset or in a copy of it made by
// `patchseg subdivide`: the run's own validation split, mesh for mesh.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "host/cl/device_context.hpp"
#include "host/core/error.hpp"
#include "host/dataset/dataset_index.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "host/eval/prediction_file.hpp"
#include "host/eval/segmentation_score.hpp"
#include "pipeline/segmenter.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/segment_options.hpp"

namespace patchseg::tools {
namespace {

struct EvaluateArgs {
  std::string dataset;
  std::string pred;
  std::vector<std::string> models;  // averaged when several
  std::string device;
  std::string split = "test";
  std::string held_out;  // a training run's folder: score its validation meshes only
  std::string layout = "auto";
  std::string labels = "auto";
  std::string pred_kind = "auto";
  std::string tie_break = "random";
  pipeline::SegmentOptions classification;  // with --model
  std::string vertex_rule = to_string(LabelTransferOptions{}.vertex_rule);
  std::uint64_t seed = 0;
  bool allow_missing = false;
  bool json = false;
};

// The names of the meshes the training run in folder `run` held out for
// validation, from its run.json.
std::set<std::string> held_out_meshes(const std::string& run) {
  const std::string path = (std::filesystem::path(run) / "run.json").string();
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot read it (is " + run + " a patchseg train --out folder?)");
  std::set<std::string> names;
  try {
    const nlohmann::json record = nlohmann::json::parse(in);
    const nlohmann::json& list = record.at("validation_meshes");
    if (!list.is_array()) throw InputError(path, "validation_meshes is not a list of mesh names");
    for (const auto& name : list) names.insert(name.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed: ") + e.what());
  }
  if (names.empty()) throw InputError(path, "the run held out no validation mesh");
  return names;
}

// Where predictions come from: a folder of files or a model.
using PredictionSource = std::function<std::optional<MeshPrediction>(const LabeledMesh&)>;

PredictionSource files_in(const EvaluateArgs& args) {
  const LabelKind kind = parse_label_kind(args.pred_kind);
  return [kind, &args](const LabeledMesh& truth) -> std::optional<MeshPrediction> {
    const auto file = find_prediction_file(args.pred, truth.entry.name);
    if (!file) {
      if (args.allow_missing) return std::nullopt;
      const std::string& n = truth.entry.name;
      throw InputError(args.pred, "no prediction file for mesh " + truth.entry.mesh_path +
                                      " (looked for " + n + ".vertex.txt, " + n + ".face.txt and " +
                                      n + ".txt; --allow-missing skips it)");
    }
    return read_prediction_file(*file, truth, kind);
  };
}

// Segments each mesh with the model: its face labels are scored as
// `segment` writes them, its vertex labels give the vertex accuracy.
PredictionSource segmented_by(pipeline::Segmenter& segmenter, const pipeline::SegmentOptions& options) {
  return [&segmenter, options](const LabeledMesh& truth) -> std::optional<MeshPrediction> {
    std::cerr << "evaluate: segmenting " << truth.entry.name << "\n";
    const pipeline::Segmentation s = segmenter.segment(truth.mesh.working, truth.mesh.input.faces, options);
    MeshPrediction prediction;
    prediction.vertex_labels = s.vertex_labels;
    prediction.face_labels = s.face_labels;
    return prediction;
  };
}

std::string pct(double fraction) {
  if (std::isnan(fraction)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << 100.0 * fraction;
  return out.str();
}

nlohmann::json nullable(double v) {
  return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
}

nlohmann::json to_json(const ClassVector& v) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : v) out.push_back(nullable(x));
  return out;
}

template <typename T>
nlohmann::json to_json(const ClassMatrix<T>& m) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& row : m) out.push_back(row);
  return out;
}

void print_json(const EvaluateArgs& args, const std::vector<MeshScore>& scores,
                const DatasetScore& s, int skipped) {
  nlohmann::json meshes = nlohmann::json::array();
  for (const auto& m : scores)
    meshes.push_back({{"name", m.name},
                      {"faces", m.num_faces},
                      {"vertices", m.num_vertices},
                      {"area_accuracy", m.area_accuracy},
                      {"face_accuracy", m.face_accuracy},
                      {"vertex_accuracy", m.vertex_accuracy ? nlohmann::json(*m.vertex_accuracy)
                                                            : nlohmann::json(nullptr)},
                      {"vote_ties", m.vote_ties},
                      {"iou", to_json(m.iou)}});
  nlohmann::json out = {
      {"dataset", args.dataset},
      {"pred", args.pred},
      {"model", args.models.size() == 1 ? nlohmann::json(args.models.front()) : nlohmann::json(args.models)},
      {"max_vertices",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.classification.max_vertices)},
      {"smoothing",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.classification.smoothing_iterations)},
      {"prior_exponent",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.classification.prior_exponent)},
      {"mirror",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(nn::to_string(args.classification.mirror))},
      {"face_vote",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(to_string(args.classification.face_vote))},
      {"face_smoothing", args.models.empty() ? nlohmann::json(nullptr)
                                             : nlohmann::json(args.classification.face_smoothing_iterations)},
      {"split", args.split},
      {"held_out", args.held_out.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.held_out)},
      {"tie_break", args.tie_break},
      {"seed", args.seed},
      {"meshes", meshes},
      {"skipped", skipped},
      {"mean",
       {{"meshes", s.num_meshes},
        {"area_accuracy", s.mean_area_accuracy},
        {"face_accuracy", s.mean_face_accuracy},
        {"vertex_accuracy", s.mean_vertex_accuracy ? nlohmann::json(*s.mean_vertex_accuracy)
                                                   : nlohmann::json(nullptr)},
        {"iou", to_json(s.iou)},
        {"mean_iou", nullable(s.mean_iou)},
        {"confusion_area", to_json(s.confusion.area)},
        {"confusion_faces", to_json(s.confusion.faces)}}}};
  std::cout << out.dump(2) << "\n";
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

void run_evaluate(const EvaluateArgs& args, const RuntimeSettings& settings) {
  DatasetIndexOptions options;
  if (args.layout != "auto") options.layout = parse_dataset_layout(args.layout);
  options.generic_label_kind = parse_label_kind(args.labels);
  const DatasetIndex index = index_dataset(args.dataset, options);
  LabelTransferOptions transfer;
  transfer.vertex_rule = parse_vertex_label_rule(args.vertex_rule);
  FaceVoteOptions vote;
  vote.tie_break = parse_vote_tie_break(args.tie_break);
  vote.seed = args.seed;
  std::unique_ptr<cl::DeviceContext> context;
  std::unique_ptr<pipeline::Segmenter> segmenter;
  PredictionSource predict;
  if (!args.models.empty()) {
    context = std::make_unique<cl::DeviceContext>(cl::DeviceContext::from_options(settings.device_options(args.device)));
    segmenter = std::make_unique<pipeline::Segmenter>(*context, args.models);
    pipeline::SegmentOptions options = args.classification;
    options.vote = vote;
    predict = segmented_by(*segmenter, options);
  } else {
    predict = files_in(args);
  }
  std::string source = args.pred;
  for (const std::string& path : args.models) source += (source.empty() ? "" : ", ") + path;

  std::set<std::string> only;  // empty: every mesh of the split
  if (!args.held_out.empty()) {
    only = held_out_meshes(args.held_out);
    std::set<std::string> missing = only;
    for (const auto& entry : index.entries)
      if (entry.split == Split::kTrain) missing.erase(entry.name);
    if (!missing.empty()) {
      throw InputError(args.dataset, "has no training mesh " + *missing.begin() + ", which " + args.held_out +
                                         " held out (" + std::to_string(missing.size()) + " missing)");
    }
  }
  std::vector<MeshScore> scores;
  int skipped = 0;
  for (const auto& entry : index.entries) {
    if (args.split != "all" && entry.split != parse_split(args.split)) continue;
    if (!only.empty() && !only.count(entry.name)) continue;
    const LabeledMesh truth = load_labeled_mesh(entry, transfer);
    const auto prediction = predict(truth);
    if (!prediction) {
      ++skipped;
      continue;
    }
    if (vote.tie_break == VoteTieBreak::kMostConfident && prediction->face_labels.empty() &&
        prediction->vertex_confidence.empty())
      throw InputError(args.pred + "/" + entry.name + ".confidence.txt",
                       "--tie-break confident needs a confidence file per mesh");
    try {
      scores.push_back(score_prediction(truth, *prediction, vote));
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {
      throw InputError(source, e.what());
    }
  }
  if (scores.empty())
    throw InputError(source, "no prediction matched a " + args.split + " mesh of " + args.dataset);
  const DatasetScore summary = summarize_scores(scores);
  if (args.json)
    print_json(args, scores, summary, skipped);
  else
    print_text(scores, summary, skipped);
}

}  // namespace

void add_evaluate_command(CLI::App& app, const RuntimeSettings& settings) {
  auto* cmd = app.add_subcommand(
      "evaluate",
      "Score predicted labels against a dataset's ground truth (area-weighted accuracy, IoU)");
  auto args = std::make_shared<EvaluateArgs>();
  cmd->add_option("--dataset", args->dataset, "Dataset folder (docs/DATASETS.md)")->required();
  auto* pred = cmd->add_option("--pred", args->pred,
                               "Folder of prediction files <name>.vertex.txt, <name>.face.txt or <name>.txt");
  auto* model = cmd->add_option("--model", args->models,
                                "Segment every mesh with this model instead; repeated, the models' probabilities "
                                "are averaged")
                    ->allow_extra_args(false);
  pred->excludes(model);
  model->excludes(pred);
  cmd->add_option("--device", args->device, "OpenCL device for --model: index or name substring");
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
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->callback([args, pred, model, &settings] {
    if (pred->count() == 0 && model->count() == 0) throw CLI::RequiredError("--pred or --model");
    if (!args->held_out.empty()) args->split = "train";
    run_evaluate(*args, settings);
  });
}

}  // namespace patchseg::tools
