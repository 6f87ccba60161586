#pragma once
// What a segmentation dataset holds: its meshes per split and subset, every
// missing or inconsistent file, and optionally the vertex-label ceiling (how
// well the per-vertex ground truth, voted back to faces, reproduces the
// per-face ground truth: the best area-weighted accuracy per-vertex labels
// can reach).

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "host/dataset/dataset_check.hpp"
#include "host/eval/part_graph.hpp"
#include "host/eval/segmentation_score.hpp"

namespace patchseg::pipeline {

struct DatasetReportOptions {
  std::string dir;
  std::string layout = "auto";  // auto, meshcnn, maron or generic
  std::string labels = "auto";  // generic layout: label files per face, vertex or auto
  std::string vertex_rule = to_string(LabelTransferOptions{}.vertex_rule);
  std::uint64_t seed = 0;  // of the vote's random tie-break (ceiling)
  bool quick = false;      // file names only: no mesh or label file is read
  bool ceiling = false;    // measure the vertex-label ceiling
  std::string export_dir;  // write each mesh's ground truth here as <name>.vertex.txt, <name>.face.txt
  // Learn the costs of boundaries between parts from the training split's
  // ground truth and write them here as JSON (host/eval/part_graph.hpp).
  std::string part_boundaries;
};

struct VertexLabelCeiling {
  std::map<Split, std::vector<MeshScore>> scores;  // per split, one per mesh
  long long ties = 0;                              // faces whose three vertex labels differ
  long long faces = 0;
  std::vector<MeshScore> all() const;
};

struct DatasetReport {
  DatasetIndex index;
  DatasetCheck check;  // with quick, the index's own problems only
  std::map<std::pair<Split, std::string>, int> meshes_per_subset;
  std::map<Split, int> meshes_per_split;
  VertexLabelCeiling ceiling;                        // empty unless options.ceiling
  std::optional<PartBoundaryCosts> part_boundaries;  // with options.part_boundaries
};

// Indexes (and unless quick, reads) the dataset. Problems are reported, not
// thrown: the caller decides (patchseg dataset exits 3 after listing them).
DatasetReport report_dataset(const DatasetReportOptions& options);

// The report as `patchseg dataset --json` prints it; `list` adds every entry.
nlohmann::json to_json(const DatasetReportOptions& options, const DatasetReport& report, bool list);

}  // namespace patchseg::pipeline
