// patchseg preprocess --dataset DIR --out CACHE: descriptors and grid maps of
// every mesh, one cache entry per mesh; entries already made with the same
// options are kept, so an interrupted run resumes where it stopped. With
// --like MODEL the options are those MODEL was trained on.

#include <filesystem>
#include <iostream>
#include <set>
#include <string>

#include "host/core/error.hpp"
#include "host/core/progress_meter.hpp"
#include "host/dataset/dataset_check.hpp"
#include "host/dataset/dataset_index.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "pipeline/preprocess_cache.hpp"
#include "nn/checkpoint.hpp"
#include "pipeline/model_inputs.hpp"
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
  pipeline::MeshInputOptions options;
};

// True when `path` holds a valid entry made with `fingerprint`.
bool is_current(const std::string& path, const std::string& fingerprint) {
  if (!std::filesystem::exists(path)) return false;
  try {
    return pipeline::read_cache_entry(path).fingerprint == fingerprint;
  } catch (const InputError& e) {
    std::cerr << "\npatchseg: remaking " << e.what() << "\n";
    return false;
  }
}

void run_preprocess(PreprocessArgs& args) {
  if (!args.like.empty()) {
    args.options = pipeline::model_inputs(nn::read_checkpoint(args.like), args.like).options;
  } else {
    args.options.grids.harmonic.weights = parse_harmonic_weights(args.weights);
    args.options.grids.alignment.angle_reference = parse_flow_angle_reference(args.flow_angles);
    args.options.descriptors.normalization.mode = parse_normalization_mode(args.normalization);
  }
  FeatureSet::parse(args.options.descriptors.feature_set);  // refuse a bad set before any work
  const DatasetIndex index = index_dataset(args.dataset);
  std::vector<DatasetEntry> entries;
  for (const auto& entry : index.entries)
    if (args.split == "all" || to_string(entry.split) == args.split) entries.push_back(entry);
  if (entries.empty()) throw InputError(args.dataset, "no labelled mesh in split '" + args.split + "'");

  const std::string fingerprint = pipeline::preprocess_fingerprint(args.options);
  require_loadable(entries);
  ProgressMeter progress("preprocess", static_cast<int>(entries.size()), std::cerr);
  int made = 0, kept = 0;
  for (const auto& entry : entries) {
    const std::filesystem::path folder = std::filesystem::path(args.out) / to_string(entry.split);
    std::filesystem::create_directories(folder);
    const std::string path = (folder / (entry.name + ".psc")).string();
    if (is_current(path, fingerprint)) {
      ++kept;
      progress.step(entry.name, true);
      continue;
    }
    const LabeledMesh labeled = load_labeled_mesh(entry);
    const pipeline::MeshInputs inputs = pipeline::compute_mesh_inputs(labeled.mesh.working, args.options);
    pipeline::CacheEntry cache;
    cache.name = entry.name;
    cache.split = to_string(entry.split);
    cache.subset = entry.subset;
    cache.mesh_path = entry.mesh_path;
    cache.fingerprint = fingerprint;
    cache.num_vertices = labeled.mesh.working.num_vertices();
    cache.channel_names = inputs.descriptors.channel_names;
    cache.descriptors.assign(inputs.descriptors.values.data(),
                             inputs.descriptors.values.data() + inputs.descriptors.values.size());
    cache.grids = inputs.grids;
    cache.vertex_labels.assign(labeled.vertex_labels.begin(), labeled.vertex_labels.end());
    pipeline::write_cache_entry(path, cache);
    ++made;
    progress.step(entry.name);
  }
  progress.finish();
  std::cout << "preprocessed " << made << " meshes, kept " << kept << " current entries in " << args.out << "\n";
}

}  // namespace

void add_preprocess_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "preprocess", "Compute descriptors and grid maps of every labelled mesh of a dataset into a cache");
  auto args = std::make_shared<PreprocessArgs>();
  cmd->add_option("--dataset", args->dataset, "Dataset folder (MeshCNN, Maron et al. or generic layout)")->required();
  cmd->add_option("--out", args->out, "Cache folder (entries go to <out>/<split>/<name>.psc)")->required();
  cmd->add_option("--split", args->split, "Which split to preprocess")
      ->check(CLI::IsMember({"all", "train", "test"}))
      ->capture_default_str();
  cmd->add_option("--features", args->options.descriptors.feature_set, "Descriptor set: WCA, SWA, SWCA, ...")
      ->capture_default_str();
  add_normalization_options(*cmd, args->normalization, args->options.descriptors.normalization.clip_fraction);
  add_curvature_smoothing_option(*cmd, args->options.descriptors.curvature.smoothing_length);
  cmd->add_option("--m", args->options.grids.patch.area_divisor, "Patch radius divisor: r_p = sqrt(area / m)")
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
  CLI::Option* like = cmd->add_option(
      "--like", args->like,
      "A trained model (models/default.psm, RUN/model.psm) whose preprocess options to use instead of the "
      "options above: a cache to train or fine-tune (train --init) a model like it on");
  // Every option but those saying which data and where shapes the cache, so each is refused beside --like;
  // an option added later is refused too until it is named here.
  const std::set<std::string> allowed_beside_like = {"--dataset", "--out", "--split", "--like", "--help"};
  for (CLI::Option* option : cmd->get_options()) {
    if (allowed_beside_like.count(option->get_name()) == 0) like->excludes(option);
  }
  cmd->callback([args] { run_preprocess(*args); });
}

}  // namespace patchseg::tools
