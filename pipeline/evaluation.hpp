#pragma once
// Scoring predicted labels against a dataset's ground truth with the paper's
// area-weighted accuracy (Eq. 5), per-class IoU and the confusion matrix
// (host/eval/segmentation_score.hpp). The predictions come from a folder of
// label files (what `patchseg segment` writes) or from models segmenting
// every mesh of the split as `segment` does.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/cl/device_selection.hpp"
#include "host/dataset/label_transfer.hpp"
#include "host/eval/segmentation_score.hpp"
#include "pipeline/segmenter.hpp"

namespace patchseg::pipeline {

struct EvaluationOptions {
  std::string dataset;               // dataset folder (docs/DATASETS.md)
  std::string pred;                  // folder of prediction files, or
  std::vector<std::string> models;   // models that segment every mesh (their probabilities averaged)
  cl::DeviceOptions device;          // OpenCL device for the models
  std::string split = "test";        // test, train or all
  std::string held_out;              // a training run's folder: score only its validation meshes
  std::string layout = "auto";       // dataset layout: auto, meshcnn, maron or generic
  std::string labels = "auto";       // generic layout: ground truth per face, vertex or auto
  std::string pred_kind = "auto";    // prediction files per vertex, face or auto
  std::string tie_break = "random";  // majority vote's three-way ties: random or confident
  std::uint64_t seed = 0;            // of the random tie-break
  SegmentOptions classification;     // with models
  std::string vertex_rule = to_string(LabelTransferOptions{}.vertex_rule);
  bool allow_missing = false;  // skip meshes without a prediction file
};

struct Evaluation {
  std::vector<MeshScore> meshes;
  DatasetScore summary;
  int skipped = 0;  // meshes without a prediction file (allow_missing)
};

// Scores every mesh of the split (or of the run's validation meshes);
// `on_mesh` hears each mesh's name before a model segments it. Throws
// InputError for a missing prediction file, a run folder whose meshes the
// dataset lacks, or predictions that match no mesh.
Evaluation evaluate(EvaluationOptions options, const std::function<void(const std::string&)>& on_mesh = {});

// The scores as `patchseg evaluate` prints them: a table per mesh, the mean,
// per-class IoU and the confusion matrix.
std::string to_text(const Evaluation& evaluation);

// The options and the scores, as `patchseg evaluate --json` prints them.
nlohmann::json to_json(const EvaluationOptions& options, const Evaluation& evaluation);

}  // namespace patchseg::pipeline
