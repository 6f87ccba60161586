#pragma once
// A training run: the classifier trained on the training meshes of one or
// more preprocess caches, in a run folder that holds everything needed to
// use the model and to continue the run:
//   checkpoint.psm  the latest epoch (atomic; a resumed run continues from it)
//   model.psm       the epoch of best validation accuracy, the latest
//                   without validation meshes (the model to use)
//   best.json       which epoch model.psm is, and its validation accuracy
//   log.csv         one line per epoch (nn/trainer.hpp);  curves.png  its plot
//   run.json        the options (a typed record a resumed run reads back),
//                   the command that repeats the run, the meshes of each split
// Killed at any moment and resumed, a run ends as if never interrupted.
//
// Data-parallel (TrainingRunOptions::communicator with several ranks, each
// process with its own device): every rank reads the caches and trains its
// part of each batch (nn/trainer.hpp); rank 0 alone validates and writes the
// run folder, and resuming works with any rank count (the checkpoint holds
// nothing of the ranks).

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/cl/device_selection.hpp"
#include "nn/trainer.hpp"

namespace patchseg::pipeline {

// A recipe's defaults for the options left unset (0, or -1 for
// samples_per_class).
struct Recipe {
  double width;
  int epochs;
  int samples_per_class;
  double lr_start, lr_end;
};
// cpu: a quarter-width network for 40 epochs, about 40 minutes on two cores;
// paper: full width, 200 epochs of 5000 samples per label, 1e-3 -> 1e-9.
inline constexpr Recipe kCpuRecipe{0.25, 40, 4000, 1e-2, 1e-5};
inline constexpr Recipe kPaperRecipe{1.0, 200, 5000, 1e-3, 1e-9};
// The first learning rate of a run started from a trained model (init) when
// none is given: the recipe's 1e-2 would throw the trained weights far away.
inline constexpr double kFineTuningLrStart = 1e-3;

struct TrainingRunOptions {
  std::vector<std::string> caches;  // their training splits are pooled (same preprocess options)
  std::string out;                  // the run folder
  std::string init;                 // a trained model to start from (fine-tuning), or empty
  std::string recipe = "cpu";       // "cpu" or "paper"
  std::string arch;                 // "vgg16" or "resnet50" (nn/models/network.hpp); empty: vgg16, or init's
  std::string schedule = "exponential";
  double width = 0, lr_start = 0, lr_end = 0;  // 0: the recipe's
  int epochs = 0;                              // 0: the recipe's
  int samples_per_class = -1;                  // -1: the recipe's; 0: every sample once per epoch
  int batch = 64;
  bool batch_norm = true;
  float dropout = 0.5f;
  double validation_fraction = 0.1;  // share of the training meshes held out, by name hash
  double validation_offset = 0;      // where the held-out share starts (folds: k/K with fraction 1/K)
  std::size_t validation_samples = 4000;
  double mirror = 0;
  std::uint64_t seed = 1;
  bool resume = false;       // continue the run in `out` from its checkpoint
  cl::DeviceOptions device;  // the OpenCL device
  std::size_t progress_every = 50;
  // The ranks of a data-parallel run (nullptr: this process alone); batch is
  // then the global batch, split over them.
  nn::Communicator* communicator = nullptr;
};

// Fills the options left unset from the named recipe (lr_start with init:
// kFineTuningLrStart); throws Error on an unknown recipe.
void apply_recipe(TrainingRunOptions& options);

// The options that define a run, as run.json records them: one key per
// option of `patchseg train`, named as the option without its dashes
// ("samples-per-class"), so a resumed run can take each option it is not
// given from the record.
nlohmann::json recorded_options(const TrainingRunOptions& options);
// The record of the run in folder `run` (its run.json "options"; empty for a
// run started before runs recorded their options). Throws InputError naming
// run.json when it is missing or malformed.
nlohmann::json read_recorded_options(const std::string& run);

// The command line that repeats the run, every option spelled out.
std::string canonical_command(const TrainingRunOptions& options);

// The names of the meshes a run held out for validation (its run.json);
// throws InputError when the folder is no run folder or held out none.
std::vector<std::string> held_out_meshes(const std::string& run);

struct TrainingRunResult {
  int epochs = 0;
  bool validated = false;     // the run had validation meshes
  int best_epoch = -1;        // 0-based epoch of model.psm
  double best_accuracy = -1;  // its validation accuracy (validated runs)
  std::string model_path;
  bool writer = true;  // this process wrote the run folder (rank 0 of a data-parallel run)
};

struct TrainingRunCallbacks {
  // One line about what the run does (the caches read, the network, each
  // epoch's summary); without it the run says nothing.
  std::function<void(const std::string&)> on_message;
  // The trainer's progress reports; without it, nn::format_progress to stderr.
  std::function<void(const nn::TrainingProgress&)> on_progress;
};

// Trains (or resumes) the run. Options left unset take the recipe's (or,
// with init, the model's architecture). Throws InputError for a run folder
// that already holds a run (without resume) or none (with resume), caches
// that disagree with each other or with init, and whatever the caches and
// the device raise; a fresh run that fails before its first checkpoint
// removes its folder again.
TrainingRunResult run_training(TrainingRunOptions options, const TrainingRunCallbacks& callbacks = {});

}  // namespace patchseg::pipeline
