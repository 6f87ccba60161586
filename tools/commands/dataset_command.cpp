// patchseg dataset DIR [--json]: what a segmentation dataset holds, per split
// and subset, and every missing or inconsistent file; --ceiling measures how
// well the per-vertex ground truth reproduces the per-face ground truth
// through the evaluation vote.

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/core/error.hpp"
#include "host/dataset/dataset_check.hpp"
#include "host/eval/segmentation_score.hpp"
#include "tools/commands/commands.hpp"

namespace patchseg::tools {
namespace {

struct DatasetArgs {
  std::string dir;
  std::string layout = "auto";
  std::string labels = "auto";
  std::string vertex_rule = to_string(LabelTransferOptions{}.vertex_rule);
  std::uint64_t seed = 0;
  bool json = false;
  bool quick = false;
  bool list = false;
  bool ceiling = false;
  std::string export_dir;
};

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

// The vertex-label ceiling: area-weighted face accuracy of the vertex ground
// truth voted back to faces, per split, mean over meshes.
struct Ceiling {
  std::map<Split, std::vector<MeshScore>> scores;
  long long ties = 0;
  long long faces = 0;
};

std::string percent(double fraction) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << 100.0 * fraction << "%";
  return out.str();
}

void run_dataset(const DatasetArgs& args) {
  DatasetIndexOptions options;
  if (args.layout != "auto") options.layout = parse_dataset_layout(args.layout);
  options.generic_label_kind = parse_label_kind(args.labels);
  if (options.generic_label_kind == LabelKind::kEdge)
    throw Error("--labels takes auto, face or vertex");
  const DatasetIndex index = index_dataset(args.dir, options);
  LabelTransferOptions transfer;
  transfer.vertex_rule = parse_vertex_label_rule(args.vertex_rule);
  FaceVoteOptions vote;
  vote.seed = args.seed;

  Ceiling ceiling;
  DatasetCheck check;
  if (args.quick) {
    check.problems = index.problems;
  } else {
    check = check_dataset(index, transfer, [&](const LabeledMesh& mesh) {
      if (!args.export_dir.empty()) export_labels(args.export_dir, mesh);
      if (!args.ceiling) return;
      MeshPrediction prediction;
      prediction.vertex_labels = mesh.vertex_labels;
      MeshScore score = score_prediction(mesh, prediction, vote);
      ceiling.ties += score.vote_ties;
      ceiling.faces += score.num_faces;
      ceiling.scores[mesh.entry.split].push_back(std::move(score));
    });
  }

  std::map<std::pair<Split, std::string>, int> counts;
  std::map<Split, int> split_counts;
  for (const auto& entry : index.entries) {
    ++counts[{entry.split, entry.subset}];
    ++split_counts[entry.split];
  }

  std::vector<MeshScore> all_scores;
  for (const auto& [split, scores] : ceiling.scores)
    all_scores.insert(all_scores.end(), scores.begin(), scores.end());

  if (args.json) {
    nlohmann::json out;
    out["dataset"] = index.root;
    out["layout"] = to_string(index.layout);
    nlohmann::json splits = nlohmann::json::object();
    for (const auto& [key, n] : counts) splits[to_string(key.first)]["subsets"][key.second] = n;
    for (const auto& [split, n] : split_counts) splits[to_string(split)]["meshes"] = n;
    out["splits"] = splits;
    out["checked"] = !args.quick;
    if (!args.quick) {
      out["entries_read"] = check.entries_read;
      out["entries_failed"] = check.entries_failed;
    }
    nlohmann::json problems = nlohmann::json::array();
    for (const auto& p : check.problems)
      problems.push_back({{"path", p.path}, {"problem", p.problem}});
    out["problems"] = problems;
    if (args.list) {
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
    if (args.ceiling && !all_scores.empty()) {
      nlohmann::json c;
      c["vertex_rule"] = args.vertex_rule;
      c["seed"] = args.seed;
      c["area_accuracy"] = summarize_scores(all_scores).mean_area_accuracy;
      for (const auto& [split, scores] : ceiling.scores)
        c["area_accuracy_" + to_string(split)] = summarize_scores(scores).mean_area_accuracy;
      c["meshes"] = all_scores.size();
      c["three_way_tie_faces"] = ceiling.ties;
      c["faces"] = ceiling.faces;
      out["vertex_label_ceiling"] = c;
    }
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "dataset  " << index.root << "\nlayout   " << to_string(index.layout) << "\n\n";
    std::cout << std::left << std::setw(7) << "split" << std::setw(16) << "subset" << std::right
              << std::setw(7) << "meshes"
              << "\n";
    for (const auto& [split, total] : split_counts) {
      for (const auto& [key, n] : counts)
        if (key.first == split)
          std::cout << std::left << std::setw(7) << to_string(split) << std::setw(16) << key.second
                    << std::right << std::setw(7) << n << "\n";
      std::cout << std::left << std::setw(7) << to_string(split) << std::setw(16) << "(all)"
                << std::right << std::setw(7) << total << "\n";
    }
    if (args.list) {
      std::cout << "\n";
      for (const auto& e : index.entries)
        std::cout << to_string(e.split) << "  " << e.subset << "  " << e.name << "  " << e.mesh_path
                  << "  " << e.labels.path << " (" << to_string(e.labels.kind)
                  << (e.labels.shared ? ", shared" : "") << ")\n";
    }
    std::cout << "\n";
    if (!args.quick)
      std::cout << "read     " << check.entries_read << " meshes with their labels, "
                << check.entries_failed << " failed\n";
    if (check.problems.empty()) {
      std::cout << "problems none\n";
    } else {
      std::cout << "problems " << check.problems.size() << "\n";
      for (const auto& p : check.problems) std::cout << "  " << p.path << ": " << p.problem << "\n";
    }
    if (args.ceiling && !all_scores.empty()) {
      std::cout << "\nvertex-label ceiling (vertex rule " << args.vertex_rule << ", vote seed "
                << args.seed << "): " << percent(summarize_scores(all_scores).mean_area_accuracy)
                << " area-weighted face accuracy, mean over " << all_scores.size() << " meshes";
      for (const auto& [split, scores] : ceiling.scores)
        std::cout << "; " << to_string(split) << " "
                  << percent(summarize_scores(scores).mean_area_accuracy);
      std::cout << "\n  " << ceiling.ties << " of " << ceiling.faces
                << " faces have three different vertex labels\n";
    }
  }
  if (!check.problems.empty())
    throw InputError(index.root, std::to_string(check.problems.size()) +
                                     " missing or inconsistent files (listed above)");
}

}  // namespace

void add_dataset_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "dataset",
      "Index a segmentation dataset: meshes per split and subset, missing or inconsistent files");
  auto args = std::make_shared<DatasetArgs>();
  cmd->add_option("dir", args->dir, "Dataset folder (layouts: docs/DATASETS.md)")->required();
  cmd->add_option("--layout", args->layout, "Layout: auto, meshcnn, maron or generic")
      ->check(CLI::IsMember({"auto", "meshcnn", "maron", "generic"}))
      ->capture_default_str();
  cmd->add_option("--labels", args->labels,
                  "Generic layout: label files are per face or per vertex (auto: by line count)")
      ->check(CLI::IsMember({"auto", "face", "vertex"}))
      ->capture_default_str();
  cmd->add_option("--vertex-rule", args->vertex_rule,
                  "How edge labels become vertex labels: face-area or edge-length")
      ->check(CLI::IsMember({"face-area", "edge-length"}))
      ->capture_default_str();
  auto* quick = cmd->add_flag("--quick", args->quick,
                              "Only look at file names; do not read meshes and labels");
  cmd->add_flag("--list", args->list, "List every entry: name, split, subset, mesh and label file");
  cmd->add_flag(
         "--ceiling", args->ceiling,
         "Measure the area-weighted face accuracy of the vertex ground truth voted back to faces")
      ->excludes(quick);
  cmd->add_option("--export-labels", args->export_dir,
                  "Write each mesh's ground truth to DIR as <name>.vertex.txt and <name>.face.txt")
      ->excludes(quick);
  cmd->add_option("--seed", args->seed, "Seed of the vote's random tie-break (--ceiling)")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->callback([args] { run_dataset(*args); });
}

}  // namespace patchseg::tools
