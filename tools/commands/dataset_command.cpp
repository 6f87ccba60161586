// patchseg dataset DIR [--json]: what a segmentation dataset holds, per split
// and subset, and every missing or inconsistent file; --ceiling measures how
// well the per-vertex ground truth reproduces the per-face ground truth
// through the evaluation vote (pipeline/dataset_report.hpp).

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "host/core/error.hpp"
#include "host/core/message_text.hpp"
#include "pipeline/dataset_report.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/dataset_options.hpp"

namespace patchseg::tools {
namespace {

std::string percent(double fraction) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << 100.0 * fraction << "%";
  return out.str();
}

void print_text(const pipeline::DatasetReportOptions& args, const pipeline::DatasetReport& report, bool list) {
  const DatasetIndex& index = report.index;
  const DatasetCheck& check = report.check;
  const std::vector<MeshScore> all_scores = report.ceiling.all();
  std::cout << "dataset  " << index.root << "\nlayout   " << to_string(index.layout) << "\n\n";
  std::cout << std::left << std::setw(7) << "split" << std::setw(16) << "subset" << std::right << std::setw(7)
            << "meshes"
            << "\n";
  for (const auto& [split, total] : report.meshes_per_split) {
    for (const auto& [key, n] : report.meshes_per_subset)
      if (key.first == split)
        std::cout << std::left << std::setw(7) << to_string(split) << std::setw(16) << key.second << std::right
                  << std::setw(7) << n << "\n";
    std::cout << std::left << std::setw(7) << to_string(split) << std::setw(16) << "(all)" << std::right << std::setw(7)
              << total << "\n";
  }
  if (list) {
    std::cout << "\n";
    for (const auto& e : index.entries)
      std::cout << to_string(e.split) << "  " << e.subset << "  " << e.name << "  " << e.mesh_path << "  "
                << e.labels.path << " (" << to_string(e.labels.kind) << (e.labels.shared ? ", shared" : "") << ")\n";
  }
  std::cout << "\n";
  if (!args.quick)
    std::cout << "read     " << check.entries_read << " meshes with their labels, " << check.entries_failed
              << " failed\n";
  if (check.problems.empty()) {
    std::cout << "problems none\n";
  } else {
    std::cout << "problems " << check.problems.size() << "\n";
    for (const auto& p : check.problems) std::cout << "  " << p.path << ": " << p.problem << "\n";
  }
  if (args.ceiling && !all_scores.empty()) {
    std::cout << "\nvertex-label ceiling (vertex rule " << args.vertex_rule << ", vote seed " << args.seed
              << "): " << percent(summarize_scores(all_scores).mean_area_accuracy)
              << " area-weighted face accuracy, mean over " << all_scores.size() << " meshes";
    for (const auto& [split, scores] : report.ceiling.scores)
      std::cout << "; " << to_string(split) << " " << percent(summarize_scores(scores).mean_area_accuracy);
    std::cout << "\n  " << report.ceiling.ties << " of " << report.ceiling.faces
              << " faces have three different vertex labels\n";
  }
  if (report.part_boundaries)
    std::cout << "\npart boundaries learned from "
              << count_of(report.part_boundaries->meshes(), "training mesh", "training meshes") << ", written to "
              << args.part_boundaries << "\n";
}

}  // namespace

void add_dataset_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "dataset", "Index a segmentation dataset: meshes per split and subset, missing or inconsistent files");
  auto args = std::make_shared<pipeline::DatasetReportOptions>();
  auto json = std::make_shared<bool>(false), list = std::make_shared<bool>(false);
  cmd->add_option("dir", args->dir, "Dataset folder (layouts: docs/DATASETS.md)")->required();
  add_dataset_reading_options(*cmd, args->layout, args->labels, args->vertex_rule);
  auto* quick = cmd->add_flag("--quick", args->quick, "Only look at file names; do not read meshes and labels");
  cmd->add_flag("--list", *list, "List every entry: name, split, subset, mesh and label file");
  cmd->add_flag("--ceiling", args->ceiling,
                "Measure the area-weighted face accuracy of the vertex ground truth voted back to faces")
      ->excludes(quick);
  cmd->add_option("--export-labels", args->export_dir,
                  "Write each mesh's ground truth to DIR as <name>.vertex.txt and <name>.face.txt")
      ->excludes(quick);
  cmd->add_option("--part-boundaries", args->part_boundaries,
                  "Learn what a boundary between two parts costs from the training split's ground truth and write "
                  "it to FILE (JSON; segment --part-graph, docs/METHOD.md \"The part graph\")")
      ->excludes(quick);
  cmd->add_option("--seed", args->seed, "Seed of the vote's random tie-break (--ceiling)")->capture_default_str();
  cmd->add_flag("--json", *json, "Print JSON instead of text");
  cmd->callback([args, json, list] {
    const pipeline::DatasetReport report = pipeline::report_dataset(*args);
    if (*json)
      std::cout << pipeline::to_json(*args, report, *list).dump(2) << "\n";
    else
      print_text(*args, report, *list);
    if (!report.check.problems.empty())
      throw InputError(report.index.root, count_of(report.check.problems.size(), "missing or inconsistent file",
                                                   "missing or inconsistent files") +
                                              " (listed above)");
  });
}

}  // namespace patchseg::tools
