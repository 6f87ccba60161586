#pragma once
// The training loop of the classifier: mini-batch SGD with momentum and
// weight decay on the softmax cross-entropy, a per-epoch learning-rate curve
// (1e-3 to 1e-9, LearningRateSchedule), class-balanced sampling (the paper
// draws 5000 random samples per label each epoch), an atomic checkpoint and
// a CSV log line after every epoch, optional validation, and progress reports.
//
// Runs are seeded and deterministic on a device: resuming from the
// checkpoint of epoch e and training on gives bit-identical weights to an
// uninterrupted run with the same options.
//
// Epoch sampling (samples_per_class = k > 0): for each class with n > 0
// samples, the class's ids are shuffled and taken cyclically until k are
// drawn (all distinct when n >= k; when n < k every sample appears
// floor(k/n) or ceil(k/n) times, a fresh shuffle per cycle); the classes'
// draws are concatenated and shuffled together, then cut into batches (the
// last one may be smaller). Classes without samples are skipped, unlabelled
// samples (label -1) are never drawn. k = 0 uses every labelled sample once,
// shuffled. Shuffles are Fisher-Yates over one std::mt19937_64 (seeded by
// `seed`, continued across epochs and stored in the checkpoint) with
// rejection-sampled bounded integers, so the order does not depend on the
// standard library.
//
// Data-parallel (TrainerOptions::communicator with several ranks, one
// process and device each): every rank draws the same epoch (the engine's
// state is the same on all: a function of the seed and the epochs drawn), and
// each global batch of batch_size samples is cut into consecutive parts, rank
// r taking samples [B r / R, B (r + 1) / R) of it, so every rank takes the same
// number of steps. The replicas start from rank 0's weights; the batch norms
// take their statistics over the whole batch, the dropout masks and mirror
// flags are those of each sample's place in the whole batch, the loss is the
// mean over the whole batch, and the gradients are summed over the ranks in
// buckets (nn/gradient_buckets.hpp) while the backward pass goes on: a step
// computes what a single process computes, up to the order of the sums. A
// batch of fewer samples than ranks (only the last of an epoch can be) is left
// out. Only the ranks' share of the writing differs: the caller gives the
// checkpoint, log and on_epoch to one rank (training_run gives them to rank 0).

#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "nn/checkpoint.hpp"
#include "nn/communicator.hpp"
#include "nn/gradient_buckets.hpp"
#include "nn/grid_mirror.hpp"
#include "nn/layers/softmax_cross_entropy.hpp"
#include "nn/models/network.hpp"
#include "nn/optim/learning_rate_schedule.hpp"
#include "nn/optim/sgd.hpp"
#include "nn/predict.hpp"
#include "nn/sample_source.hpp"

namespace patchseg::nn {

// A progress report, every `progress_every` batches and after each epoch.
struct TrainingProgress {
  int epoch = 0;  // 0-based
  int epochs = 0;
  std::size_t batch = 0;    // batches done in this epoch
  std::size_t batches = 0;  // batches in this epoch
  double learning_rate = 0.0;
  double loss = 0.0;                // mean training loss of the epoch so far
  double accuracy = 0.0;            // training accuracy of the epoch so far
  double samples_per_second = 0.0;  // this epoch so far
  double eta_seconds = 0.0;         // to the end of the run at that speed
};

// The summary of one epoch (also one line of the CSV log).
struct EpochRecord {
  int epoch = 0;  // 0-based
  double learning_rate = 0.0;
  std::size_t samples = 0;
  double loss = 0.0;
  double accuracy = 0.0;
  double seconds = 0.0;
  bool validated = false;
  double validation_loss = 0.0;
  double validation_accuracy = 0.0;
};

// The records of a CSV log written by the trainer (TrainerOptions::log_path),
// its columns found by the header's names; an empty list when the file does
// not exist. Throws InputError naming the file when a column is missing or
// a cell is not a number.
std::vector<EpochRecord> read_training_log(const std::string& path);

// "epoch 3/200 batch 120/625 lr 9.3e-04 loss 1.2345 acc 0.567 1234.5 samples/s ETA 1h02m"
std::string format_progress(const TrainingProgress& progress);

struct TrainerOptions {
  int epochs = 200;                 // the paper's
  int batch_size = 64;              // the paper's
  int samples_per_class = 5000;     // the paper's per-epoch draw; 0 = every sample once
  LearningRateSchedule schedule{};  // 1e-3 -> 1e-9, exponential by default
  float momentum = 0.9f;            // the paper is silent (VGG's value)
  float weight_decay = 5e-4f;       // the paper is silent (VGG's value)
  std::uint64_t seed = 1;           // sampling order
  // Share of the training samples mirrored across the flow direction
  // (nn/grid_mirror.hpp), drawn per sample and epoch from the sampler's engine.
  double mirror_probability = 0.0;
  // The ranks of a data-parallel run (nullptr or one rank: this process
  // alone); it must outlive the trainer.
  Communicator* communicator = nullptr;
  // Gradient bucket size of a data-parallel run (nn/gradient_buckets.hpp):
  // large enough that a sum is not dominated by its latency, small enough
  // that the first ones start early in the backward pass.
  std::size_t bucket_bytes = std::size_t{1} << 20;
  std::string inputs;  // stored in the checkpoint (TrainingState::inputs)
  // Written atomically after every epoch when not empty.
  std::string checkpoint_path;
  // CSV log, one line per epoch, when not empty: truncated with a header by
  // a run that starts at epoch 0, cut back to the checkpoint's epochs and
  // appended to by a resumed run (so a kill never leaves a repeated epoch).
  std::string log_path;
  int validation_chunk = kDefaultInferenceChunk;
  // Validate on this many samples of the validation source, a fixed subset
  // drawn once from `seed` (apart from the sampling order); 0 = all.
  std::size_t validation_samples = 0;
  std::size_t progress_every = 50;  // batches between progress reports
  // Progress reports; default: one line to stderr (format_progress).
  std::function<void(const TrainingProgress&)> on_progress;
  // Called after each epoch, after validation and the log line and before
  // the checkpoint: what it writes is redone by a run resumed from the
  // previous checkpoint, so it must be a function of the epoch's state.
  std::function<void(const EpochRecord&)> on_epoch;
};

class Trainer {
 public:
  // The model and its context must outlive the trainer. Throws
  // patchseg::Error on invalid options.
  Trainer(Network& model, TrainerOptions options = {});

  // Continues from a checkpoint written by a run with the same options
  // (model and its seed, batch size, sampling, schedule, optimizer and seed; the epoch
  // count may differ). Throws InputError naming the file and the mismatch.
  void resume(const std::string& checkpoint_path);

  // Trains one epoch (the next one) and returns its record; validates on
  // `validation` when given, writes the checkpoint and the log line.
  EpochRecord train_epoch(SampleSource& train, SampleSource* validation = nullptr);
  // Trains the remaining epochs.
  std::vector<EpochRecord> fit(SampleSource& train, SampleSource* validation = nullptr);

  // The ids of the next epoch's samples in training order (advances the
  // sampler; train_epoch calls it).
  std::vector<std::size_t> draw_epoch(const SampleSource& train);
  // Which of `count` samples to mirror (1) this epoch; all 0, drawing
  // nothing, when mirror_probability is 0.
  std::vector<std::int32_t> draw_mirrors(std::size_t count);

  const TrainingState& state() const { return state_; }
  const TrainerOptions& options() const { return options_; }
  Network& model() { return *model_; }
  Sgd& optimizer() { return sgd_; }
  // The gradient sums of a data-parallel run (nullptr for one process).
  const GradientBuckets* gradient_buckets() const { return buckets_ ? &*buckets_ : nullptr; }

 private:
  // Several ranks: rank 0's weights everywhere, synchronised batch norms, the gradient buckets.
  void start_data_parallel();
  std::uint64_t bounded(std::uint64_t n);  // uniform in [0, n)
  template <typename T>
  void shuffle(std::vector<T>& v);
  void write_log(const EpochRecord& record);
  // Keeps the header and the first state_.epoch lines of the log.
  void truncate_log() const;

  Network* model_;
  TrainerOptions options_;
  Sgd sgd_;
  SoftmaxCrossEntropy loss_;
  std::mt19937_64 rng_;
  TrainingState state_;
  std::optional<GridMirror> mirror_;  // made only when mirror_probability > 0
  int ranks_ = 1, rank_ = 0;
  std::optional<GradientBuckets> buckets_;  // made only for several ranks
  Tensor inputs_;
  std::vector<int> labels_;
  std::vector<std::size_t> validation_ids_;  // the fixed subset, drawn on first use
};

}  // namespace patchseg::nn
