// patchseg train --cache CACHE [--cache CACHE2 ...] --out RUN: trains the
// classifier (VGG16 or ResNet50, --arch) on the preprocessed training meshes, validating on a
// held-out part of them; with --init MODEL it starts from a trained model's
// weights (fine-tuning). The run folder and its files: pipeline/training_run.hpp.
// Under mpirun (a build with PATCHSEG_MPI) every rank trains its part of each
// batch on its own device: docs/SCALE_OUT.md.

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include <memory>

#include "host/cl/device_selection.hpp"
#include "host/core/error.hpp"
#include "pipeline/training_run.hpp"
#include "tools/commands/commands.hpp"
#ifdef PATCHSEG_WITH_MPI
#include "nn/mpi_communicator.hpp"
#endif

namespace patchseg::tools {
namespace {

// --resume: the options not given on the command line are the run's own,
// from the record in its run.json, so `train --out RUN --resume` continues
// RUN as it was started.
void take_recorded_options(CLI::App& command, const std::string& out) {
  const std::string record_path = out + "/run.json";
  if (!std::filesystem::exists(record_path)) return;  // the run then says what is missing
  const nlohmann::json recorded = pipeline::read_recorded_options(out);
  for (const auto& [name, value] : recorded.items()) {
    CLI::Option* option = command.get_option_no_throw("--" + name);
    if (option == nullptr || option->count() > 0) continue;
    std::vector<std::string> values;
    for (const nlohmann::json& v : value.is_array() ? value : nlohmann::json::array({value}))
      values.push_back(v.is_string() ? v.get<std::string>() : v.dump());
    option->add_result(values);
    try {
      option->run_callback();
    } catch (const CLI::Error& e) {
      throw InputError(record_path, "recorded " + name + ": " + e.what());
    }
  }
}

// A share in [0, 1): a share of 1 would hold out every mesh, or drop every
// activation.
CLI::Validator share_below_one() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !(value >= 0.0 && value < 1.0))
          return "a share in [0, 1) is needed, not " + text;
        return {};
      },
      "[0, 1)");
}

// The device of a rank that names none: the local rank's among the devices
// the default choice takes from (the GPUs, else the CPUs, else all), so the
// ranks on one machine spread over its GPUs; on one CPU device they share it,
// each on the cores mpirun binds it to.
cl::DeviceOptions rank_device(cl::DeviceOptions options, int local_rank) {
  if (!options.spec.empty()) return options;
  const std::vector<cl::DeviceInfo> devices = cl::list_devices(options);
  for (const char* type : {"GPU", "CPU"}) {
    std::vector<int> of_type;
    for (const cl::DeviceInfo& d : devices)
      if (d.type == type) of_type.push_back(d.index);
    if (!of_type.empty()) {
      options.spec = std::to_string(of_type[static_cast<std::size_t>(local_rank) % of_type.size()]);
      return options;
    }
  }
  if (!devices.empty()) options.spec = std::to_string(local_rank % static_cast<int>(devices.size()));
  return options;
}

// The ranks of an mpirun launch; nullptr for one process.
std::unique_ptr<nn::Communicator> open_communicator(const MpiLaunch& launch) {
  if (!launch.launched()) return nullptr;
#ifdef PATCHSEG_WITH_MPI
  return std::make_unique<nn::MpiCommunicator>(nullptr, nullptr);
#else
  throw UsageError("launched as one of " + std::to_string(launch.size) +
                   " MPI ranks, but this patchseg was built without MPI (configure with -DPATCHSEG_MPI=ON)");
#endif
}

}  // namespace

void add_train_command(CLI::App& app, const RuntimeSettings& settings) {
  auto* cmd = app.add_subcommand("train", "Train the classifier on a preprocess cache");
  auto a = std::make_shared<pipeline::TrainingRunOptions>();
  auto device = std::make_shared<std::string>();
  cmd->add_option("--cache", a->caches,
                  "Preprocess cache (patchseg preprocess --out); repeated, the caches' training meshes are pooled "
                  "(same preprocess options; a mesh name in several caches goes to one side of the validation split); "
                  "with --resume, the run's own if not given")
      ->allow_extra_args(false);
  cmd->add_option("--out", a->out, "Run folder: checkpoint.psm, model.psm, log.csv, curves.png")->required();
  cmd->add_option("--init", a->init,
                  "Start from this trained model's weights (fine-tuning; its width, and caches made with its "
                  "preprocess options: preprocess --like MODEL) instead of a random initialization; the "
                  "optimizer, learning-rate curve and epochs start afresh, the curve at 1e-3 unless --lr-start "
                  "is given");
  cmd->add_option("--recipe", a->recipe,
                  "Defaults: cpu (width 0.25, 40 epochs, 4000 samples/label, lr 1e-2 -> 1e-5) or "
                  "paper (width 1, 200 epochs, 5000 samples/label, lr 1e-3 -> 1e-9)")
      ->check(CLI::IsMember({"cpu", "paper"}))
      ->capture_default_str();
  cmd->add_option("--arch", a->arch,
                  "Network: vgg16 (the paper's) or resnet50 (bottleneck residual network, docs/METHOD.md); "
                  "vgg16 unless --init names a model, whose network it then is")
      ->check(CLI::IsMember({"vgg16", "resnet50"}));
  cmd->add_option("--width", a->width, "Channel width multiplier (recipe's if not given)")->check(CLI::PositiveNumber);
  cmd->add_option("--epochs", a->epochs, "Epochs (recipe's if not given)")->check(CLI::PositiveNumber);
  cmd->add_option("--samples-per-class", a->samples_per_class,
                  "Samples drawn per label each epoch, 0 = every sample (recipe's if not given)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--lr-start", a->lr_start, "First learning rate (recipe's if not given; 1e-3 with --init)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--lr-end", a->lr_end, "Last learning rate (recipe's if not given)")->check(CLI::PositiveNumber);
  cmd->add_option("--schedule", a->schedule, "Learning-rate curve: exponential, linear, constant")
      ->check(CLI::IsMember({"exponential", "linear", "constant"}))
      ->capture_default_str();
  cmd->add_option("--batch", a->batch, "Mini-batch size (under mpirun the global batch, split over the ranks)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--batch-norm", a->batch_norm, "Batch normalization after each convolution")->capture_default_str();
  cmd->add_option("--dropout", a->dropout, "Dropout after fc6 and fc7")
      ->check(share_below_one())
      ->capture_default_str();
  cmd->add_option("--validation-fraction", a->validation_fraction,
                  "Share of the training meshes held out for validation (by name hash)")
      ->check(share_below_one())
      ->capture_default_str();
  cmd->add_option("--validation-offset", a->validation_offset,
                  "Where the held-out share starts in the name-hash order: fold k of K is "
                  "--validation-fraction 1/K --validation-offset k/K")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--validation-samples", a->validation_samples,
                  "Validation samples scored each epoch (fixed subset), 0 = all")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Initialization and sampling seed")->capture_default_str();
  cmd->add_option("--mirror", a->mirror,
                  "Share of the training samples mirrored across the flow direction each epoch "
                  "(left and right limbs are mirror images)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--device", *device, "OpenCL device: index or name substring");
  cmd->add_option("--progress-every", a->progress_every, "Batches between progress lines")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--resume", a->resume,
                "Continue the run in --out from its checkpoint, with the options it was started with "
                "(those given here must agree with them)");
  cmd->callback([cmd, a, device, &settings] {
    if (a->resume) take_recorded_options(*cmd, a->out);
    if (a->caches.empty() && !a->resume) throw CLI::RequiredError("--cache");
    a->device = settings.device_options(*device);
    const std::unique_ptr<nn::Communicator> communicator = open_communicator(settings.mpi);
    if (communicator) a->device = rank_device(a->device, settings.mpi.local_rank);
    a->communicator = communicator.get();
    pipeline::TrainingRunCallbacks callbacks;
    if (!communicator || communicator->rank() == 0)  // one report of the run, rank 0's
      callbacks.on_message = [](const std::string& line) { std::cerr << "patchseg train: " << line << "\n"; };
    const pipeline::TrainingRunResult r = pipeline::run_training(*a, callbacks);
    if (!r.writer) return;
    std::cout << "trained " << r.epochs << " epochs; ";
    if (r.validated)
      std::cout << "best validation accuracy " << r.best_accuracy << " at epoch " << r.best_epoch + 1;
    else
      std::cout << "no validation meshes, so the model is the latest epoch";
    std::cout << "; model " << r.model_path << "\n";
  });
}

}  // namespace patchseg::tools
