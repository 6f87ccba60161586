#pragma once
// Refiner checkpoints: a DiffusionNet's configuration and parameters, the
// Adam moments and the training state in one file, written atomically. The
// format (docs/CHECKPOINT.md, "Refiner checkpoints") is the binary container
// of host/core/binary_container.hpp with magic "PSGREFN\0", a JSON header and
// one float32 array per tensor. Every reading failure is an InputError naming
// the file; a model is changed only after every check has passed.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "nn/models/diffusion_net.hpp"
#include "nn/optim/adam.hpp"

namespace patchseg::nn {

inline constexpr std::uint32_t kDiffusionNetCheckpointVersion = 2;

// Where a refiner's training stands after `epoch` completed epochs.
struct DiffusionNetTrainingState {
  int epoch = 0;   // completed epochs; the next one to run
  int epochs = 0;  // planned epochs
  AdamOptions adam{};
  std::uint64_t adam_steps = 0;
  std::uint64_t seed = 0;  // the order of the meshes in epoch e is drawn from seed + e
  double last_loss = 0.0;  // area-weighted training loss and accuracy of the last epoch
  double last_accuracy = 0.0;
  double validation_loss = 0.0;  // the same on the validation meshes (0 without them)
  double validation_accuracy = 0.0;
  int validation_meshes = 0;
  // What the network reads, as JSON the network does not interpret (the
  // pipeline writes and reads it: pipeline/refiner_inputs.hpp).
  std::string inputs;
};

struct DiffusionNetCheckpoint {
  DiffusionNetOptions model;
  DiffusionNetTrainingState training;
  std::map<std::string, std::vector<float>> tensors;  // "<parameter>", "<parameter>.adam_mean", ".adam_square"
};

// The model's parameters and, with `adam`, their moments.
void save_diffusion_net(const std::string& path, DiffusionNet& model, const Adam* adam,
                        const DiffusionNetTrainingState& training);
DiffusionNetCheckpoint read_diffusion_net(const std::string& path);
// Copies the parameters into `model` (and the moments and step count into
// `adam`, if given); InputError naming `path` when the architecture or a
// tensor differs.
void restore_diffusion_net(const DiffusionNetCheckpoint& checkpoint, const std::string& path, DiffusionNet& model,
                           Adam* adam);

}  // namespace patchseg::nn
