// patchseg report RESULTS... -o PAGE.html [--dataset DIR]: one self-contained
// HTML page of segment outputs (each OUT.ply, or folders of them), the meshes
// in a 3D view coloured by part or confidence, with the accuracy where ground
// truth is known (pipeline/result_page.hpp).

#include <iomanip>
#include <iostream>
#include <memory>

#include "pipeline/result_page.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/dataset_options.hpp"

namespace patchseg::tools {
namespace {

struct ReportArgs {
  std::vector<std::string> results;
  std::string out;
  pipeline::ResultPageOptions page;
};

void run_report(ReportArgs& a) {
  pipeline::check_result_page_scripts(a.page);
  pipeline::SegmentResultSet set = pipeline::read_segment_results(a.results);
  a.page.run = set.run;
  const pipeline::ResultPage page = pipeline::write_result_page(a.out, set.results, a.page);
  for (const std::string& note : set.notes) std::cerr << "patchseg: " << note << "\n";
  for (const std::string& note : page.notes) std::cerr << "patchseg: " << note << "\n";
  std::cout << "wrote " << a.out << ": " << page.meshes << (page.meshes == 1 ? " mesh" : " meshes") << ", "
            << page.html.size() / 1024 << " KiB";
  if (page.summary)
    std::cout << ", accuracy " << std::fixed << std::setprecision(2) << 100.0 * page.summary->mean_area_accuracy
              << "% over " << page.summary->num_meshes << (page.summary->num_meshes == 1 ? " mesh" : " meshes");
  std::cout << "\n";
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("report", "Write an HTML page of segment outputs: 3D views, legend, accuracy");
  auto a = std::make_shared<ReportArgs>();
  cmd->add_option("results", a->results,
                  "Segment outputs: OUT.ply files (their label files beside them) or folders of them (with "
                  "summary.json, when present)")
      ->required();
  cmd->add_option("-o,--out", a->out, "The page to write (.html)")->required();
  cmd->add_option("--title", a->page.title, "The page's title")->capture_default_str();
  cmd->add_option("--dataset", a->page.dataset,
                  "Ground truth: a dataset (docs/DATASETS.md) whose meshes are named as the results; without it, "
                  "label files beside the inputs that summary.json names");
  cmd->add_option("--split", a->page.split, "The dataset's split the results come from: test, train or all")
      ->check(CLI::IsMember({"test", "train", "all"}))
      ->capture_default_str();
  add_dataset_reading_options(*cmd, a->page.layout, a->page.labels, a->page.vertex_rule);
  cmd->add_option("--three-js", a->page.three_js_dir,
                  "Folder of three.js r111 (build/three.min.js, examples/js/controls/OrbitControls.js), inlined "
                  "into the page")
      ->capture_default_str();
  cmd->callback([a] { run_report(*a); });
}

}  // namespace patchseg::tools
