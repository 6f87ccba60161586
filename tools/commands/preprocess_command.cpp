// patchseg preprocess --dataset DIR --out CACHE: descriptors and grid maps of
// every mesh into a cache (pipeline/preprocess_dataset.hpp). With --like
// MODEL the options are those MODEL was trained on. With --shard K/N (or, under
// mpirun, the rank and the rank count) only every N-th mesh from the K-th:
// docs/SCALE_OUT.md.

#include <omp.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include "host/core/error.hpp"
#include "host/core/progress_meter.hpp"
#include "host/core/stage_timings.hpp"
#include "pipeline/preprocess_dataset.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/descriptor_options.hpp"

namespace patchseg::tools {
namespace {

struct PreprocessArgs {
  std::string dataset;
  std::string out;
  std::string like;  // a model whose recorded preprocess options replace the ones below
  std::string split = "all";
  std::string weights = "auto";
  std::string normalization = "minmax";
  std::string flow_angles = to_string(FlowAlignmentOptions{}.angle_reference);
  std::string shard;  // "K/N"; "" = the mpirun rank and size, or the whole dataset
  pipeline::MeshInputOptions options;
  bool timings = false;
};

// "K/N" with 0 <= K < N; throws UsageError naming --shard otherwise.
std::pair<int, int> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  int k = -1, n = 0;
  const bool read = slash != std::string::npos && CLI::detail::lexical_cast(text.substr(0, slash), k) &&
                    CLI::detail::lexical_cast(text.substr(slash + 1), n);
  if (!read || n < 1 || k < 0 || k >= n) {
    throw UsageError("--shard " + text + ": K/N with 0 <= K < N is needed (shard K of N, from 0)");
  }
  return {k, n};
}

void run_preprocess(PreprocessArgs& args, const MpiLaunch& launch) {
  const auto start = std::chrono::steady_clock::now();
  pipeline::PreprocessOptions options{args.dataset, args.out, args.split, args.options};
  StageTimings timings;
  if (args.timings) options.timings = &timings;
  if (!args.shard.empty()) {
    std::tie(options.shard, options.shards) = parse_shard(args.shard);
  } else if (launch.launched()) {
    options.shard = launch.rank;
    options.shards = launch.size;
  }
  if (!args.like.empty()) {
    options.inputs = pipeline::model_preprocess_options(args.like);
  } else {
    options.inputs.grids.harmonic.weights = parse_harmonic_weights(args.weights);
    options.inputs.grids.alignment.angle_reference = parse_flow_angle_reference(args.flow_angles);
    options.inputs.descriptors.normalization.mode = parse_normalization_mode(args.normalization);
  }
  std::unique_ptr<ProgressMeter> progress;
  pipeline::PreprocessCallbacks callbacks;
  callbacks.on_start = [&](int meshes) { progress = std::make_unique<ProgressMeter>("preprocess", meshes, std::cerr); };
  callbacks.on_mesh = [&](const std::string& name, bool kept) { progress->step(name, kept); };
  callbacks.on_message = [](const std::string& line) { std::cerr << "\npatchseg: " << line << "\n"; };
  const pipeline::PreprocessSummary summary = pipeline::preprocess_dataset(options, callbacks);
  progress->finish();
  if (args.timings) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << format_stage_timings(timings, seconds,
                                      "preprocess timings, summed over " + std::to_string(summary.made) +
                                          " meshes made, one per thread on " + std::to_string(omp_get_max_threads()) +
                                          " threads");
  }
  std::cout << "preprocessed " << summary.made << " meshes, kept " << summary.kept << " current entries in "
            << args.out;
  if (options.shards > 1) std::cout << " (shard " << options.shard << "/" << options.shards << ")";
  std::cout << "\n";
}

}  // namespace

void add_preprocess_command(CLI::App& app, const RuntimeSettings& settings) {
  auto* cmd = app.add_subcommand("preprocess",
                                 "Compute descriptors and grid maps of every labelled mesh of a dataset into a cache");
  auto args = std::make_shared<PreprocessArgs>();
  cmd->add_option("--dataset", args->dataset, "Dataset folder (MeshCNN, Maron et al. or generic layout)")->required();
  cmd->add_option("--out", args->out, "Cache folder (entries go to <out>/<split>/<name>.psc)")->required();
  cmd->add_option("--split", args->split, "Which split to preprocess")
      ->check(CLI::IsMember({"all", "train", "test"}))
      ->capture_default_str();
  cmd->add_option("--features", args->options.descriptors.feature_set, "Descriptor set: WCA, SWA, SWCA, ...")
      ->check(feature_set_check())
      ->capture_default_str();
  add_normalization_options(*cmd, args->normalization, args->options.descriptors.normalization.clip_fraction);
  add_curvature_smoothing_option(*cmd, args->options.descriptors.curvature.smoothing_length);
  add_curvature_taubin_option(*cmd, args->options.descriptors.curvature.taubin_steps);
  add_taubin_option(*cmd, args->options.taubin_steps);
  cmd->add_option("--m", args->options.grids.patch.area_divisor, "Patch radius divisor: r_p = sqrt(area / m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--resolution", args->options.grids.grid.resolution, "Grid cells per side")
      ->check(CLI::Range(4, 256))
      ->capture_default_str();
  cmd->add_option("--weights", args->weights,
                  "Harmonic map weights: cotan, intrinsic (Delaunay), auto (cotan, intrinsic where it folds)")
      ->check(CLI::IsMember({"auto", "intrinsic", "cotan"}))
      ->capture_default_str();
  cmd->add_option("--flow-angles", args->flow_angles,
                  "Flow direction at a patch centre from face gradients measured from the middle of their wedge "
                  "(wedge-centre: mirror images align alike) or from its first edge (first-edge: caches made "
                  "before this option)")
      ->check(CLI::IsMember({to_string(FlowAngleReference::kWedgeCentre), to_string(FlowAngleReference::kFirstEdge)}))
      ->capture_default_str();
  cmd->add_flag("--timings", args->timings,
                "Print the wall-clock seconds of each stage (reading, spectrum, descriptors, patches, maps, grid "
                "maps, writing), summed over the meshes, to stderr");
  cmd->add_option("--shard", args->shard,
                  "Make only shard K of N (from 0): the meshes K, K+N, K+2N, ... in the dataset's order, so N "
                  "processes share the work (default under mpirun: the rank and the rank count)");
  CLI::Option* like = cmd->add_option(
      "--like", args->like,
      "A trained model (models/default.psm, RUN/model.psm) whose preprocess options to use instead of the "
      "options above: a cache to train or fine-tune (train --init) a model like it on");
  // Every option but those saying which data and where shapes the cache, so each is refused beside --like;
  // an option added later is refused too until it is named here.
  const std::set<std::string> allowed_beside_like = {"--dataset", "--out",  "--split",  "--like",
                                                     "--shard",   "--help", "--timings"};
  for (CLI::Option* option : cmd->get_options()) {
    if (allowed_beside_like.count(option->get_name()) == 0) like->excludes(option);
  }
  cmd->callback([args, &settings] { run_preprocess(*args, settings.mpi); });
}

}  // namespace patchseg::tools
