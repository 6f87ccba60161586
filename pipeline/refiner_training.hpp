#pragma once
// Training the global refinement network (pipeline/refiner.hpp) on a
// dataset's meshes and the patch network's probabilities for them, as
// `patchseg segment --probabilities` writes them (PREDICTIONS/<name>.probabilities.npy,
// one row of class probabilities per vertex of the mesh file). The
// probabilities should be out-of-fold, from patch models that did not train
// on the mesh (docs/METHOD.md, "The global refinement"): the refiner learns
// to correct the patch network's mistakes, which its own training meshes
// hardly show.
//
// One Adam step per mesh (the whole surface is one sample), the loss the
// softmax cross-entropy weighted by vertex area; the order of the meshes
// drawn afresh each epoch from the seed. After every epoch the refiner file
// is written (atomically) with the state to resume from.

#include <cstdint>
#include <functional>
#include <string>

#include "host/cl/device_selection.hpp"
#include "pipeline/refiner_inputs.hpp"

namespace patchseg::pipeline {

struct RefinerTrainingOptions {
  std::string dataset;  // a dataset folder (docs/DATASETS.md)
  std::string split = "train";
  std::string predictions;  // folder of <name>.probabilities.npy
  std::string out;          // the refiner file to write
  int epochs = 200;
  // Meshes held out for validation by name hash (pipeline/cache_sample_source.hpp's rule).
  double validation_fraction = 0.1;
  double validation_offset = 0.0;
  RefinerInputOptions inputs;
  int width = 64;  // nn::DiffusionNetOptions
  int blocks = 4;
  float learning_rate = 1e-3f;  // Adam
  std::uint64_t seed = 1;       // weights and mesh order
  bool resume = false;          // continue `out` (its architecture and inputs; these options' epochs)
  cl::DeviceOptions device;
};

struct RefinerEpoch {
  int epoch = 0, epochs = 0;      // epochs completed, planned
  double loss = 0, accuracy = 0;  // training meshes: mean area-weighted loss and vertex-area accuracy
  double validation_loss = 0, validation_accuracy = 0;
  bool validated = false;               // validation meshes exist
  double seconds = 0, eta_seconds = 0;  // this epoch; the epochs left at this run's mean pace
};

struct RefinerTrainingCallbacks {
  std::function<void(const std::string&)> on_message;
  std::function<void(int, int)> on_mesh_prepared;  // (done, total)
  std::function<void(const RefinerEpoch&)> on_epoch;
};

struct RefinerTrainingResult {
  int train_meshes = 0, validation_meshes = 0, skipped_meshes = 0;  // skipped: no probabilities file
  int first_epoch = 0;                                              // 0, or where a resume started
  RefinerEpoch first, last;                                         // the first and last epoch run
};

// Throws UsageError when `out` exists without resume, InputError naming the
// file for a missing dataset, predictions folder or refiner to resume, a
// probabilities file of another shape than its mesh, or when no mesh has
// probabilities.
RefinerTrainingResult train_refiner(const RefinerTrainingOptions& options,
                                    const RefinerTrainingCallbacks& callbacks = {});

// PREDICTIONS/<name>.probabilities.npy: where segment --out-dir leaves a mesh's probabilities.
std::string probabilities_path(const std::string& predictions, const std::string& name);

}  // namespace patchseg::pipeline
