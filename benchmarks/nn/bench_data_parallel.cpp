// Data-parallel training speed: the trainer (nn/trainer.hpp) on synthetic
// C x 32 x 32 grids, in one process or as one rank of an mpirun launch (a
// build with PATCHSEG_MPI), the global batch fixed. benchmarks/nn/
// bench_data_parallel.sh runs it at 1 rank of one thread, 1 rank of two
// threads and 2 ranks of one thread each and computes the scaling.
// One JSON line per timed epoch and a summary line of the medians, from rank 0:
//   {"bench": "data_parallel", "ranks": 2, "width": 0.25, "batch": 64,
//    "steps": 20, "samples_per_s": ..., "step_s": ..., "wait_s": ...,
//    "allreduce_s": ..., "allreduce_share": ..., "gradient_bytes": ...,
//    "bucket_bytes": ..., "buckets": ...}
// step_s is the median time of a step; wait_s the time per step spent waiting
// for the gradient sums after the backward pass (what the overlap leaves
// exposed); allreduce_s the time of one blocking sum of the whole gradient
// (measured apart, after training: what a step would spend without overlap),
// allreduce_share = allreduce_s / step_s.

#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <memory>
#include <random>
#include <vector>

#include "benchmarks/bench_json.hpp"
#include "benchmarks/bench_median.hpp"
#include "host/cl/device_context.hpp"
#include "nn/memory_sample_source.hpp"
#include "nn/models/vgg16.hpp"
#include "nn/trainer.hpp"
#include "tools/runtime_settings.hpp"
#ifdef PATCHSEG_WITH_MPI
#include "nn/mpi_communicator.hpp"
#endif

using namespace patchseg;

namespace {

// `per_class` uniform-noise samples of each of 8 classes.
nn::MemorySampleSource noise_samples(int channels, int per_class, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> noise(-1.0f, 1.0f);
  const std::size_t count = static_cast<std::size_t>(8 * per_class);
  std::vector<float> inputs(count * static_cast<std::size_t>(channels) * 32 * 32);
  for (float& v : inputs) v = noise(rng);
  std::vector<int> labels(count);
  for (std::size_t i = 0; i < count; ++i) labels[i] = static_cast<int>(i % 8);
  return nn::MemorySampleSource({1, channels, 32, 32}, std::move(inputs), std::move(labels));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Data-parallel training speed"};
  double width = 0.25;
  int batch = 64, steps = 20, epochs = 4, channels = 50;
  std::size_t bucket_bytes = nn::TrainerOptions{}.bucket_bytes;
  bool batch_norm = true;
  app.add_option("--width", width, "width multiplier (0.25: the cpu recipe's)")->capture_default_str();
  app.add_option("--batch", batch, "global batch (64: train's default)")->capture_default_str();
  app.add_option("--steps", steps, "steps per epoch")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--epochs", epochs, "epochs; the first is warm-up, the rest timed")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  app.add_option("--channels", channels, "input channels")->capture_default_str();
  app.add_option("--bucket-bytes", bucket_bytes, "gradient bucket size")->capture_default_str();
  app.add_option("--batch-norm", batch_norm,
                 "batch normalization (synchronised over the ranks: two gathers per layer and step)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const tools::RuntimeSettings settings = tools::read_runtime_settings();
    tools::apply_runtime_settings(settings);
    std::unique_ptr<nn::Communicator> communicator;
#ifdef PATCHSEG_WITH_MPI
    if (settings.mpi.launched()) communicator = std::make_unique<nn::MpiCommunicator>(&argc, &argv);
#endif
    if (settings.mpi.launched() && !communicator) throw Error("launched by mpirun, but built without MPI");
    const int rank = communicator ? communicator->rank() : 0;
    const int ranks = communicator ? communicator->size() : 1;
    patchseg::cl::DeviceContext context = patchseg::cl::DeviceContext::from_options(settings.device_options());
    nn::Vgg16Options model_options;
    model_options.input_channels = channels;
    model_options.width = width;
    model_options.batch_norm = batch_norm;
    nn::Vgg16 model(context, model_options);
    nn::MemorySampleSource samples = noise_samples(channels, 64, 5);
    nn::TrainerOptions options;
    options.epochs = epochs;
    options.batch_size = batch;
    options.samples_per_class = batch * steps / 8;
    options.schedule = {nn::ScheduleKind::kConstant, 1e-3, 1e-3};
    options.communicator = communicator.get();
    options.bucket_bytes = bucket_bytes;
    options.progress_every = 1000000;
    options.on_progress = [](const nn::TrainingProgress&) {};
    nn::Trainer trainer(model, options);
    std::vector<double> step_seconds, waits;
    double waited = 0.0;
    for (int e = 0; e < epochs; ++e) {
      const nn::EpochRecord r = trainer.train_epoch(samples);
      const nn::GradientBuckets* buckets = trainer.gradient_buckets();
      const double wait = buckets ? (buckets->seconds_waiting() - waited) / steps : 0.0;
      waited = buckets ? buckets->seconds_waiting() : 0.0;
      if (e == 0) continue;  // warm-up: kernels compiled, buffers made
      step_seconds.push_back(r.seconds / steps);
      waits.push_back(wait);
      if (rank == 0) {
        std::cout << "{\"bench\": \"data_parallel\", \"kind\": \"epoch\", \"ranks\": " << ranks << ", \"epoch\": " << e
                  << ", \"samples_per_s\": " << static_cast<double>(r.samples) / r.seconds
                  << ", \"step_s\": " << r.seconds / steps << ", \"wait_s\": " << wait << "}" << std::endl;
      }
    }
    // One blocking sum of the whole gradient, apart from any computation.
    std::size_t gradient_values = 0;
    for (nn::Parameter* p : model.parameters()) gradient_values += p->grad.size();
    std::vector<double> sums;
    if (communicator) {
      std::vector<float> gradient(gradient_values, 1.0f);
      for (int i = 0; i < 12; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        communicator->start_sum(gradient);
        communicator->wait_sums();
        if (i >= 2) sums.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
    }
    const double step_s = bench::median(step_seconds);
    const double allreduce_s = sums.empty() ? 0.0 : bench::median(sums);
    if (rank == 0) {
      std::cout << "{\"bench\": \"data_parallel\", \"kind\": \"summary\", \"device\": \""
                << bench::json_escape(context.info().name) << "\", \"ranks\": " << ranks << ", \"width\": " << width
                << ", \"batch_norm\": " << (batch_norm ? "true" : "false") << ", \"batch\": " << batch
                << ", \"steps\": " << steps << ", \"epochs_timed\": " << epochs - 1
                << ", \"samples_per_s\": " << batch / step_s << ", \"step_s\": " << step_s
                << ", \"wait_s\": " << bench::median(waits) << ", \"allreduce_s\": " << allreduce_s
                << ", \"allreduce_share\": " << allreduce_s / step_s
                << ", \"gradient_bytes\": " << gradient_values * sizeof(float) << ", \"bucket_bytes\": " << bucket_bytes
                << ", \"buckets\": " << (trainer.gradient_buckets() ? trainer.gradient_buckets()->bucket_count() : 0)
                << "}" << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_data_parallel: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
