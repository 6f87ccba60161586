// patchseg refine train --dataset D --predictions P --out R: trains the
// global refinement network (pipeline/refiner_training.hpp) on the dataset's
// meshes and the patch network's probabilities for them (patchseg segment
// --probabilities --out-dir P); `segment` and `evaluate --refiner R` apply it.

#include <iomanip>
#include <iostream>
#include <memory>

#include "host/core/error.hpp"
#include "host/core/progress_meter.hpp"
#include "pipeline/refiner_training.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/device_option.hpp"

namespace patchseg::tools {

void add_refine_command(CLI::App& app, const RuntimeSettings& settings) {
  auto* refine = app.add_subcommand("refine", "The global refinement network after the patch network");
  refine->require_subcommand(1);
  auto* cmd = refine->add_subcommand(
      "train", "Train the refinement network on a dataset and the patch network's probabilities for its meshes");
  auto a = std::make_shared<pipeline::RefinerTrainingOptions>();
  auto device = std::make_shared<std::string>();
  cmd->add_option("--dataset", a->dataset, "Dataset folder with the meshes and their labels (docs/DATASETS.md)")
      ->required();
  cmd->add_option("--split", a->split, "The dataset's split to train on")->capture_default_str();
  cmd->add_option("--predictions", a->predictions,
                  "Folder of <name>.probabilities.npy (patchseg segment --probabilities --out-dir), ideally "
                  "out-of-fold; meshes without one are left out")
      ->required();
  cmd->add_option("--out", a->out, "The refiner file to write (after every epoch)")->required();
  cmd->add_option("--epochs", a->epochs, "Epochs (one step per mesh each)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--validation-fraction", a->validation_fraction,
                  "Share of the meshes held out for validation (by name hash, as patchseg train)")
      ->check(CLI::Range(0.0, 0.99))
      ->capture_default_str();
  cmd->add_option("--validation-offset", a->validation_offset, "Where the held-out share starts")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--eigenpairs", a->inputs.eigenpairs, "Eigenpairs of the diffusion basis")
      ->check(CLI::Range(2, 4096))
      ->capture_default_str();
  cmd->add_option("--descriptors", a->inputs.descriptors,
                  "Descriptor letters read beside the probabilities (S, W, C, A), or none")
      ->transform([](std::string letters) { return letters == "none" ? std::string{} : letters; })
      ->check(CLI::Validator(
          [](std::string& letters) -> std::string {
            try {
              if (!letters.empty()) FeatureSet::parse(letters);
              return {};
            } catch (const Error& e) {
              return e.what();
            }
          },
          "LETTERS"))
      ->capture_default_str();
  cmd->add_option("--width", a->width, "Channels of the network")->check(CLI::Range(1, 4096))->capture_default_str();
  cmd->add_option("--blocks", a->blocks, "Diffusion blocks")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--lr", a->learning_rate, "Adam's learning rate")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--seed", a->seed, "Weights and mesh order")->capture_default_str();
  cmd->add_flag("--resume", a->resume,
                "Continue training --out to --epochs with its own architecture, inputs and optimizer state");
  add_device_option(*cmd, *device);
  cmd->callback([a, device, &settings] {
    a->device = settings.device_options(*device);
    pipeline::RefinerTrainingCallbacks callbacks;
    callbacks.on_message = [](const std::string& line) { std::cerr << "patchseg refine: " << line << "\n"; };
    std::unique_ptr<ProgressMeter> preparing;
    callbacks.on_mesh_prepared = [&preparing](int done, int total) {
      if (!preparing) preparing = std::make_unique<ProgressMeter>("refiner inputs", total, std::cerr);
      preparing->step({});
      if (done == total) preparing->finish();
    };
    callbacks.on_epoch = [](const pipeline::RefinerEpoch& e) {
      std::cerr << std::fixed << std::setprecision(4) << "epoch " << e.epoch << "/" << e.epochs << ": loss " << e.loss
                << ", area accuracy " << e.accuracy;
      if (e.validated)
        std::cerr << "; validation loss " << e.validation_loss << ", area accuracy " << e.validation_accuracy;
      std::cerr << std::setprecision(1) << " (" << e.seconds << " s, ETA " << format_duration(e.eta_seconds) << ")\n";
    };
    const pipeline::RefinerTrainingResult r = pipeline::train_refiner(*a, callbacks);
    std::cout << "trained the refiner on " << r.train_meshes << " meshes (" << r.validation_meshes
              << " for validation) from epoch " << r.first_epoch << " to " << r.last.epoch << std::fixed
              << std::setprecision(4) << ": loss " << r.first.loss << " -> " << r.last.loss;
    if (r.last.validated) std::cout << ", validation area accuracy " << r.last.validation_accuracy;
    std::cout << "; wrote " << a->out << "\n";
  });
}

}  // namespace patchseg::tools
