// patchseg evaluate --dataset DIR (--pred DIR | --model FILE) [--json]:
// scores predicted labels (files, or a model segmenting every mesh of the
// split) against a dataset's ground truth (pipeline/evaluation.hpp) and
// prints a table per mesh, the mean, per-class IoU and the confusion matrix.
// --held-out RUN scores only the training meshes the run held out for
// validation, in this dataset or in a copy of it made by `patchseg subdivide`.

#include <iostream>
#include <memory>

#include "pipeline/evaluation.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/dataset_options.hpp"
#include "tools/commands/segment_options.hpp"

namespace patchseg::tools {

void add_evaluate_command(CLI::App& app, const RuntimeSettings& settings) {
  auto* cmd = app.add_subcommand(
      "evaluate", "Score predicted labels against a dataset's ground truth (area-weighted accuracy, IoU)");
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
  add_dataset_reading_options(*cmd, args->layout, args->labels, args->vertex_rule);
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
      std::cout << pipeline::to_text(evaluation);
  });
}

}  // namespace patchseg::tools
