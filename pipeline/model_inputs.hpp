#pragma once
// What a trained model reads: the preprocess options and channel names of its
// training data. The checkpoint keeps this as an opaque JSON record
// (nn::TrainingState::inputs); the pipeline writes it when training starts and
// reads it to compute a new mesh's inputs (segment, preprocess --like,
// train --init).

#include <string>
#include <vector>

#include "nn/checkpoint.hpp"
#include "pipeline/mesh_inputs.hpp"

namespace patchseg::pipeline {

struct ModelInputs {
  MeshInputOptions options;
  std::vector<std::string> channel_names;
};

// The record stored in a checkpoint for data made with the preprocess
// options of `fingerprint` (preprocess_fingerprint) and these channels.
std::string describe_model_inputs(const std::string& fingerprint, const std::vector<std::string>& channel_names);

// Throws InputError(path, ...) when the checkpoint carries no record, the
// record is malformed, or it disagrees with the model's input shape.
ModelInputs model_inputs(const nn::Checkpoint& checkpoint, const std::string& path);

}  // namespace patchseg::pipeline
