#include "pipeline/evaluation.hpp"

#include <cmath>
#include <iomanip>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "host/cl/device_context.hpp"
#include "host/core/error.hpp"
#include "host/core/file_context.hpp"
#include "host/dataset/body_part_label.hpp"
#include "host/dataset/dataset_index.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "host/eval/prediction_file.hpp"
#include "pipeline/training_run.hpp"

namespace patchseg::pipeline {
namespace {

// Where predictions come from: a folder of files or a model.
using PredictionSource = std::function<std::optional<MeshPrediction>(const LabeledMesh&)>;

PredictionSource files_in(const EvaluationOptions& args) {
  const LabelKind kind = parse_label_kind(args.pred_kind);
  return [kind, &args](const LabeledMesh& truth) -> std::optional<MeshPrediction> {
    const auto file = find_prediction_file(args.pred, truth.entry.name, kind);
    if (!file) {
      if (args.allow_missing) return std::nullopt;
      const std::string& n = truth.entry.name;
      const std::string looked_for = kind == LabelKind::kAuto ? n + ".vertex.txt, " + n + ".face.txt and " + n + ".txt"
                                                              : n + "." + to_string(kind) + ".txt and " + n + ".txt";
      throw InputError(args.pred, "no prediction file for mesh " + truth.entry.mesh_path + " (looked for " +
                                      looked_for + "; --allow-missing skips it)");
    }
    return read_prediction_file(*file, truth, kind);
  };
}

// Segments each mesh with the model: its face labels are scored as
// `segment` writes them, its vertex labels give the vertex accuracy.
PredictionSource segmented_by(Segmenter& segmenter, const SegmentOptions& options,
                              const std::function<void(const std::string&)>& on_mesh) {
  return [&segmenter, options, on_mesh](const LabeledMesh& truth) -> std::optional<MeshPrediction> {
    if (on_mesh) on_mesh(truth.entry.name);
    const Segmentation s = naming_file(truth.mesh.path, [&] { return segmenter.segment(truth.mesh, options); });
    MeshPrediction prediction;
    prediction.vertex_labels = s.vertex_labels;
    prediction.face_labels = s.face_labels;
    return prediction;
  };
}

nlohmann::json nullable(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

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

std::string pct(double fraction) {
  if (std::isnan(fraction)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << 100.0 * fraction;
  return out.str();
}

}  // namespace

Evaluation evaluate(EvaluationOptions args, const std::function<void(const std::string&)>& on_mesh) {
  if (!args.held_out.empty()) args.split = "train";
  DatasetIndexOptions options;
  if (args.layout != "auto") options.layout = parse_dataset_layout(args.layout);
  options.generic_label_kind = parse_label_kind(args.labels);
  const DatasetIndex index = index_dataset(args.dataset, options);
  LabelTransferOptions transfer;
  transfer.vertex_rule = parse_vertex_label_rule(args.vertex_rule);
  transfer.allow_unlabelled = true;  // debris faces of a perturbed copy (patchseg perturb): scored nowhere
  FaceVoteOptions vote;
  vote.tie_break = parse_vote_tie_break(args.tie_break);
  vote.seed = args.seed;
  std::unique_ptr<cl::DeviceContext> context;
  std::unique_ptr<Segmenter> segmenter;
  PredictionSource predict;
  if (!args.models.empty()) {
    context = std::make_unique<cl::DeviceContext>(cl::DeviceContext::from_options(args.device));
    segmenter = std::make_unique<Segmenter>(*context, args.models);
    SegmentOptions segment_options = args.classification;
    segment_options.vote = vote;
    predict = segmented_by(*segmenter, segment_options, on_mesh);
  } else {
    predict = files_in(args);
  }
  std::string source = args.pred;
  for (const std::string& path : args.models) source += (source.empty() ? "" : ", ") + path;

  std::set<std::string> only;  // empty: every mesh of the split
  if (!args.held_out.empty()) {
    const std::vector<std::string> held_out = held_out_meshes(args.held_out);
    only.insert(held_out.begin(), held_out.end());
    std::set<std::string> missing = only;
    for (const auto& entry : index.entries)
      if (entry.split == Split::kTrain) missing.erase(entry.name);
    if (!missing.empty()) {
      throw InputError(args.dataset, "has no training mesh " + *missing.begin() + ", which " + args.held_out +
                                         " held out (" + std::to_string(missing.size()) + " missing)");
    }
  }
  Evaluation evaluation;
  for (const auto& entry : index.entries) {
    if (args.split != "all" && entry.split != parse_split(args.split)) continue;
    if (!only.empty() && !only.count(entry.name)) continue;
    const LabeledMesh truth = load_labeled_mesh(entry, transfer);
    const auto prediction = predict(truth);
    if (!prediction) {
      ++evaluation.skipped;
      continue;
    }
    if (vote.tie_break == VoteTieBreak::kMostConfident && prediction->face_labels.empty() &&
        prediction->vertex_confidence.empty())
      throw InputError(args.pred + "/" + entry.name + ".confidence.txt",
                       "--tie-break confident needs a confidence file per mesh");
    try {
      evaluation.meshes.push_back(score_prediction(truth, *prediction, vote));
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {
      throw InputError(source, e.what());
    }
  }
  if (evaluation.meshes.empty())
    throw InputError(source, "no prediction matched a " + args.split + " mesh of " + args.dataset);
  evaluation.summary = summarize_scores(evaluation.meshes);
  return evaluation;
}

std::string to_text(const Evaluation& evaluation) {
  const std::vector<MeshScore>& scores = evaluation.meshes;
  const DatasetScore& s = evaluation.summary;
  const int skipped = evaluation.skipped;
  std::ostringstream text;
  std::size_t width = 4;
  for (const auto& m : scores) width = std::max(width, m.name.size());
  const auto row = [&](const std::string& name, const std::string& faces, const std::string& area,
                       const std::string& face, const std::string& vertex, const std::string& ties,
                       const std::string& islands) {
    text << std::left << std::setw(static_cast<int>(width) + 2) << name << std::right << std::setw(7) << faces
         << std::setw(10) << area << std::setw(10) << face << std::setw(10) << vertex << std::setw(7) << ties
         << std::setw(11) << islands << "\n";
  };
  row("mesh", "faces", "area %", "face %", "vertex %", "ties", "islands %");
  for (const auto& m : scores)
    row(m.name, std::to_string(m.num_faces), pct(m.area_accuracy), pct(m.face_accuracy),
        m.vertex_accuracy ? pct(*m.vertex_accuracy) : "-", std::to_string(m.vote_ties), pct(m.impossible_island_share));
  row("mean (" + std::to_string(s.num_meshes) + " meshes)", "", pct(s.mean_area_accuracy), pct(s.mean_face_accuracy),
      s.mean_vertex_accuracy ? pct(*s.mean_vertex_accuracy) : "-", "", pct(s.mean_impossible_island_share));
  if (skipped > 0) text << skipped << " meshes without a prediction file were skipped\n";
  text << "\naccuracy (Eq. 5, mean over meshes of area-weighted face accuracy): " << pct(s.mean_area_accuracy)
       << "%\nislands %: the area in predicted islands that touch no part their label may touch\n"
       << "\nper-class IoU (area-weighted, %)\n";
  for (int c = 0; c < kNumBodyParts; ++c)
    text << "  " << c + 1 << " " << std::left << std::setw(10) << body_part_name(c + 1) << std::right << std::setw(8)
         << pct(s.iou[static_cast<std::size_t>(c)]) << "\n";
  text << "  mean IoU    " << std::setw(8) << pct(s.mean_iou) << "\n";
  text << "\nconfusion (rows true, columns predicted; % of the meshes' total area, each mesh "
          "weighs 1)\n     ";
  for (int c = 1; c <= kNumBodyParts; ++c) text << std::setw(7) << c;
  text << "\n";
  for (int t = 0; t < kNumBodyParts; ++t) {
    text << "  " << t + 1 << "  ";
    for (int p = 0; p < kNumBodyParts; ++p)
      text << std::setw(7)
           << pct(s.confusion.area[static_cast<std::size_t>(t)][static_cast<std::size_t>(p)] / s.num_meshes);
    text << "\n";
  }
  return text.str();
}

nlohmann::json to_json(const EvaluationOptions& args, const Evaluation& evaluation) {
  const std::vector<MeshScore>& scores = evaluation.meshes;
  const DatasetScore& s = evaluation.summary;
  nlohmann::json meshes = nlohmann::json::array();
  for (const auto& m : scores)
    meshes.push_back(
        {{"name", m.name},
         {"faces", m.num_faces},
         {"vertices", m.num_vertices},
         {"area_accuracy", m.area_accuracy},
         {"face_accuracy", m.face_accuracy},
         {"vertex_accuracy", m.vertex_accuracy ? nlohmann::json(*m.vertex_accuracy) : nlohmann::json(nullptr)},
         {"vote_ties", m.vote_ties},
         {"impossible_island_share", m.impossible_island_share},
         {"iou", to_json(m.iou)}});
  nlohmann::json out = {
      {"dataset", args.dataset},
      {"pred", args.pred},
      {"model", args.models.size() == 1 ? nlohmann::json(args.models.front()) : nlohmann::json(args.models)},
      {"max_vertices",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.classification.max_vertices)},
      {"more_max_vertices",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.classification.more_max_vertices)},
      {"smoothing",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.classification.smoothing_iterations)},
      {"prior_exponent",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.classification.prior_exponent)},
      {"mirror",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(nn::to_string(args.classification.mirror))},
      {"face_vote",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(to_string(args.classification.face_vote))},
      {"face_smoothing",
       args.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.classification.face_smoothing_iterations)},
      {"refiner",
       args.classification.refiner.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.classification.refiner)},
      {"split", args.split},
      {"held_out", args.held_out.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.held_out)},
      {"tie_break", args.tie_break},
      {"seed", args.seed},
      {"meshes", meshes},
      {"skipped", evaluation.skipped},
      {"mean",
       {{"meshes", s.num_meshes},
        {"area_accuracy", s.mean_area_accuracy},
        {"face_accuracy", s.mean_face_accuracy},
        {"vertex_accuracy", s.mean_vertex_accuracy ? nlohmann::json(*s.mean_vertex_accuracy) : nlohmann::json(nullptr)},
        {"impossible_island_share", s.mean_impossible_island_share},
        {"iou", to_json(s.iou)},
        {"mean_iou", nullable(s.mean_iou)},
        {"confusion_area", to_json(s.confusion.area)},
        {"confusion_faces", to_json(s.confusion.faces)}}}};
  return out;
}

}  // namespace patchseg::pipeline
