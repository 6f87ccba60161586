#pragma once
// Checkpoints: a model's configuration and state, the optimizer's momentum
// buffers and the training state in one file, written atomically. The format
// is documented field by field in docs/CHECKPOINT.md: a binary container
// (host/core/binary_container.hpp) with magic "PSGCKPT\0", a JSON header
// (model configuration, training state, tensor names and shapes) and one
// float32 array per tensor. Version-1 checkpoints (the unaligned layout of
// earlier releases) still load.
//
// Reading verifies the magic, the version, the sizes (a truncated file is
// reported as such), the checksum, and, when loading into a model, that the
// architecture matches; every failure is an InputError naming the file.

#include <cstdint>
#include <string>
#include <vector>

#include "host/core/fnv1a.hpp"
#include "nn/models/network.hpp"
#include "nn/optim/learning_rate_schedule.hpp"
#include "nn/optim/sgd.hpp"

namespace patchseg::nn {

// The version written: 2, the binary container; read: 1 and 2.
inline constexpr std::uint32_t kCheckpointVersion = 2;

// Where a training run stands after `epoch` completed epochs; with the model,
// its momentum buffers and the same trainer options this is all a run needs
// to continue bit-identically.
struct TrainingState {
  int epoch = 0;                      // completed epochs; the next one to run
  int epochs = 0;                     // planned epochs (the schedule's length)
  std::uint64_t optimizer_steps = 0;  // SGD updates so far
  std::uint64_t samples_seen = 0;     // training samples so far
  std::string sampler_rng;            // std::mt19937_64 state, in its standard text form
  LearningRateSchedule schedule{};    // the curve; rate(epoch, epochs) is the next rate
  SgdOptions sgd{};                   // momentum and weight decay (the rate comes from schedule)
  int batch_size = 0;
  int samples_per_class = 0;        // 0: every sample once per epoch
  std::uint64_t seed = 0;           // the trainer's seed
  double mirror_probability = 0.0;  // share of training samples mirrored (nn/grid_mirror.hpp)
  double last_loss = 0.0;           // mean training loss of the last epoch
  double last_accuracy = 0.0;       // training accuracy of the last epoch
  // What the model reads, as JSON the network does not interpret (the
  // pipeline layer writes and reads it: pipeline/model_inputs.hpp). Empty
  // for models trained on other data.
  std::string inputs;
};

struct CheckpointTensor {
  std::string name;  // "conv1_1.weight", "conv1_1.weight.velocity", ...
  Shape shape;
  std::vector<float> values;  // shape.count() values
};

// A checkpoint file in memory.
struct Checkpoint {
  NetworkOptions model;
  std::uint64_t model_training_steps = 0;  // Network::training_steps()
  TrainingState training;
  std::vector<CheckpointTensor> tensors;
  const CheckpointTensor* find(const std::string& name) const;
};

// The model's state tensors, plus "<parameter>.velocity" for every parameter
// `sgd` (if given) has a velocity for.
Checkpoint capture_checkpoint(Network& model, const Sgd* sgd, const TrainingState& training);
void write_checkpoint(const std::string& path, const Checkpoint& checkpoint);
// Throws InputError(path, ...) on a missing, truncated, corrupt or
// unsupported file.
Checkpoint read_checkpoint(const std::string& path);

// Copies a checkpoint into a model (and the velocities into `sgd`, if
// given). Throws InputError(path, ...) when the architecture or a tensor
// differs; `path` only names the source in messages.
void restore_checkpoint(const Checkpoint& checkpoint, const std::string& path, Network& model, Sgd* sgd);

// capture + write, and read + restore (returning the training state).
void save_checkpoint(const std::string& path, Network& model, const Sgd* sgd, const TrainingState& training);
TrainingState load_checkpoint(const std::string& path, Network& model, Sgd* sgd);

// The differences between two configurations that change the architecture
// ("width 0.25 in the checkpoint, 0.125 in the model"; only the architecture
// when that differs), empty when they match.
// The seed, dropout probability and batch-norm options do not count.
std::vector<std::string> architecture_differences(const NetworkOptions& checkpoint, const NetworkOptions& model);

using patchseg::fnv1a64;

}  // namespace patchseg::nn
