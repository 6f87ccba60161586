#include "pipeline/dataset_report.hpp"

#include <filesystem>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/dataset/label_file.hpp"

namespace patchseg::pipeline {
namespace {

// Writes <name>.vertex.txt and <name>.face.txt (one label per face of the file)
// of the ground truth, in the format `patchseg evaluate --pred` reads.
void export_labels(const std::string& dir, const LabeledMesh& mesh) {
  std::filesystem::create_directories(dir);
  write_label_file(dir + "/" + mesh.entry.name + ".vertex.txt", mesh.vertex_labels.values());
  std::vector<int> per_file_face(static_cast<std::size_t>(mesh.num_file_faces), 0);
  for (std::size_t t = mesh.face_labels.size(); t-- > 0;)
    per_file_face[static_cast<std::size_t>(mesh.mesh.input_face_polygon[t])] = mesh.face_labels[t];
  write_label_file(dir + "/" + mesh.entry.name + ".face.txt", per_file_face);
}

}  // namespace

std::vector<MeshScore> VertexLabelCeiling::all() const {
  std::vector<MeshScore> every;
  for (const auto& [split, split_scores] : scores) every.insert(every.end(), split_scores.begin(), split_scores.end());
  return every;
}

DatasetReport report_dataset(const DatasetReportOptions& args) {
  DatasetIndexOptions options;
  if (args.layout != "auto") options.layout = parse_dataset_layout(args.layout);
  options.generic_label_kind = parse_label_kind(args.labels);
  if (options.generic_label_kind == LabelKind::kEdge) throw Error("--labels takes auto, face or vertex");
  DatasetReport report;
  report.index = index_dataset(args.dir, options);
  LabelTransferOptions transfer;
  transfer.vertex_rule = parse_vertex_label_rule(args.vertex_rule);
  FaceVoteOptions vote;
  vote.seed = args.seed;
  if (args.quick) {
    report.check.problems = report.index.problems;
  } else {
    if (!args.part_boundaries.empty()) report.part_boundaries.emplace(kNumBodyParts);
    report.check = check_dataset(report.index, transfer, [&](const LabeledMesh& mesh) {
      if (!args.export_dir.empty()) export_labels(args.export_dir, mesh);
      if (report.part_boundaries && mesh.entry.split == Split::kTrain)
        report.part_boundaries->add(mesh.mesh.input, mesh.face_labels);
      if (!args.ceiling) return;
      MeshPrediction prediction;
      prediction.vertex_labels = mesh.vertex_labels;
      MeshScore score = score_prediction(mesh, prediction, vote);
      report.ceiling.ties += score.vote_ties;
      report.ceiling.faces += score.num_faces;
      report.ceiling.scores[mesh.entry.split].push_back(std::move(score));
    });
  }
  for (const auto& entry : report.index.entries) {
    ++report.meshes_per_subset[{entry.split, entry.subset}];
    ++report.meshes_per_split[entry.split];
  }
  if (report.part_boundaries) {
    if (report.part_boundaries->meshes() == 0)
      throw InputError(args.dir, "no training mesh was read to learn the part boundaries from");
    write_file_atomically(args.part_boundaries,
                          [&](std::ostream& out) { out << report.part_boundaries->to_json().dump(1) << "\n"; });
  }
  return report;
}

nlohmann::json to_json(const DatasetReportOptions& args, const DatasetReport& report, bool list) {
  const DatasetIndex& index = report.index;
  const DatasetCheck& check = report.check;
  nlohmann::json out;
  out["dataset"] = index.root;
  out["layout"] = to_string(index.layout);
  nlohmann::json splits = nlohmann::json::object();
  for (const auto& [key, n] : report.meshes_per_subset) splits[to_string(key.first)]["subsets"][key.second] = n;
  for (const auto& [split, n] : report.meshes_per_split) splits[to_string(split)]["meshes"] = n;
  out["splits"] = splits;
  out["checked"] = !args.quick;
  if (!args.quick) {
    out["entries_read"] = check.entries_read;
    out["entries_failed"] = check.entries_failed;
  }
  nlohmann::json problems = nlohmann::json::array();
  for (const auto& p : check.problems) problems.push_back({{"path", p.path}, {"problem", p.problem}});
  out["problems"] = problems;
  if (list) {
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& e : index.entries)
      entries.push_back({{"name", e.name},
                         {"split", to_string(e.split)},
                         {"subset", e.subset},
                         {"mesh", e.mesh_path},
                         {"labels", e.labels.path},
                         {"label_kind", to_string(e.labels.kind)},
                         {"soft_labels", e.labels.soft_path},
                         {"shared_labels", e.labels.shared}});
    out["entries"] = entries;
  }
  const std::vector<MeshScore> all_scores = report.ceiling.all();
  if (args.ceiling && !all_scores.empty()) {
    nlohmann::json c;
    c["vertex_rule"] = args.vertex_rule;
    c["seed"] = args.seed;
    c["area_accuracy"] = summarize_scores(all_scores).mean_area_accuracy;
    for (const auto& [split, scores] : report.ceiling.scores)
      c["area_accuracy_" + to_string(split)] = summarize_scores(scores).mean_area_accuracy;
    c["meshes"] = all_scores.size();
    c["three_way_tie_faces"] = report.ceiling.ties;
    c["faces"] = report.ceiling.faces;
    out["vertex_label_ceiling"] = c;
  }
  if (report.part_boundaries) {
    out["part_boundaries"] = report.part_boundaries->to_json();
    out["part_boundaries"]["file"] = args.part_boundaries;
  }
  return out;
}

}  // namespace patchseg::pipeline
