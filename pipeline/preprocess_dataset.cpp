#include "pipeline/preprocess_dataset.hpp"

#include <atomic>
#include <exception>
#include <filesystem>
#include <mutex>

#include "host/core/error.hpp"
#include "host/core/file_context.hpp"
#include "host/dataset/dataset_check.hpp"
#include "host/dataset/dataset_index.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "pipeline/body_mesh.hpp"
#include "pipeline/model_inputs.hpp"
#include "pipeline/preprocess_cache.hpp"

namespace patchseg::pipeline {
namespace {

// True when `path` holds a valid entry made with `fingerprint`.
bool is_current(const std::string& path, const std::string& fingerprint, const PreprocessCallbacks& callbacks) {
  if (!std::filesystem::exists(path)) return false;
  try {
    return read_cache_entry(path).fingerprint == fingerprint;
  } catch (const InputError& e) {
    if (callbacks.on_message) callbacks.on_message(std::string("remaking ") + e.what());
    return false;
  }
}

CacheEntry make_entry(const DatasetEntry& entry, const MeshInputOptions& options, const std::string& fingerprint,
                      StageTimings* timings) {
  StageTimer reading(timings, Stage::kRead);
  const LabeledMesh labeled = load_labeled_mesh(entry);
  // The inputs of the body, as segment computes them (debris and vertices in
  // no face left out, unit scale), with the labels of its vertices.
  const BodyMesh body = extract_body(labeled.mesh);
  reading.stop();
  const MeshInputs inputs =
      naming_file(entry.mesh_path, [&] { return compute_mesh_inputs(body.mesh, options, timings); });
  VertexData<int> body_labels(body.input_vertex.size());
  for (std::size_t v = 0; v < body.input_vertex.size(); ++v)
    body_labels[v] = labeled.vertex_labels[body.input_vertex[v]];
  CacheEntry cache = make_cache_entry(inputs, fingerprint, body_labels);
  cache.name = entry.name;
  cache.split = to_string(entry.split);
  cache.subset = entry.subset;
  cache.mesh_path = entry.mesh_path;
  return cache;
}

std::filesystem::path split_folder(const PreprocessOptions& options, const DatasetEntry& entry) {
  return std::filesystem::path(options.out) / to_string(entry.split);
}

}  // namespace

PreprocessSummary preprocess_dataset(const PreprocessOptions& options, const PreprocessCallbacks& callbacks) {
  FeatureSet::parse(options.inputs.descriptors.feature_set);  // refuse a bad set before any work
  if (options.shards < 1 || options.shard < 0 || options.shard >= options.shards) {
    throw UsageError("shard " + std::to_string(options.shard) + "/" + std::to_string(options.shards) +
                     ": the shard must be in 0 .. " + std::to_string(options.shards - 1));
  }
  const std::vector<DatasetEntry> all = split_entries(index_dataset(options.dataset), options.split);
  std::vector<DatasetEntry> entries;
  for (std::size_t i = static_cast<std::size_t>(options.shard); i < all.size();
       i += static_cast<std::size_t>(options.shards))
    entries.push_back(all[i]);

  const std::string fingerprint = preprocess_fingerprint(options.inputs);
  StageTimer checking(options.timings, Stage::kRead);
  require_loadable(entries);
  checking.stop();
  if (callbacks.on_start) callbacks.on_start(static_cast<int>(entries.size()));
  for (const auto& entry : entries) std::filesystem::create_directories(split_folder(options, entry));
  // One mesh per thread: a small mesh spends much of its time in steps that
  // run on one thread (reading, the spectrum, the descriptors), and an entry
  // does not depend on the number of threads. The callbacks are called one at
  // a time.
  std::mutex callback_mutex;
  PreprocessCallbacks one_at_a_time;
  one_at_a_time.on_message = [&](const std::string& line) {
    const std::lock_guard lock(callback_mutex);
    if (callbacks.on_message) callbacks.on_message(line);
  };
  PreprocessSummary summary;
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  const int count = static_cast<int>(entries.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < count; ++i) {
    if (failed) continue;
    const DatasetEntry& entry = entries[i];
    try {
      const std::string path = (split_folder(options, entry) / (entry.name + ".psc")).string();
      StageTimer reading(options.timings, Stage::kRead);
      const bool kept = is_current(path, fingerprint, one_at_a_time);
      reading.stop();
      if (!kept) {
        const CacheEntry made = make_entry(entry, options.inputs, fingerprint, options.timings);
        const StageTimer writing(options.timings, Stage::kWrite);
        write_cache_entry(path, made);
      }
      const std::lock_guard lock(callback_mutex);
      ++(kept ? summary.kept : summary.made);
      if (callbacks.on_mesh) callbacks.on_mesh(entry.name, kept);
    } catch (...) {
      const std::lock_guard lock(callback_mutex);
      if (!failure) failure = std::current_exception();
      failed = true;
    }
  }
  if (failure) std::rethrow_exception(failure);
  return summary;
}

MeshInputOptions model_preprocess_options(const std::string& path) {
  return model_inputs(nn::read_checkpoint(path), path).options;
}

}  // namespace patchseg::pipeline
