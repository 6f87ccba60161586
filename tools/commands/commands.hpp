#pragma once
// Each subcommand adds itself to the application; the callback it sets runs
// the command and throws patchseg errors, which main maps to exit codes.
// Commands that use the environment's settings keep a reference to main's
// RuntimeSettings, which outlives the parse.

#include <CLI/CLI.hpp>

#include "tools/runtime_settings.hpp"

namespace patchseg::tools {

void add_info_command(CLI::App& app);
void add_mannequin_command(CLI::App& app);
void add_preprocess_command(CLI::App& app, const RuntimeSettings& settings);
void add_geodesic_command(CLI::App& app);
void add_patch_command(CLI::App& app);
void add_dataset_command(CLI::App& app);
void add_evaluate_command(CLI::App& app, const RuntimeSettings& settings);
void add_devices_command(CLI::App& app, const RuntimeSettings& settings);
void add_tune_command(CLI::App& app, const RuntimeSettings& settings);
void add_features_command(CLI::App& app);
void add_train_command(CLI::App& app, const RuntimeSettings& settings);
void add_segment_command(CLI::App& app, const RuntimeSettings& settings);
void add_subdivide_command(CLI::App& app);
void add_perturb_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_refine_command(CLI::App& app, const RuntimeSettings& settings);

}  // namespace patchseg::tools
