#pragma once
// Preprocessing a dataset: the descriptors and grid maps of every labelled
// mesh of a split, one cache entry per mesh (pipeline/preprocess_cache.hpp).
// Entries already made with the same options are kept, so an interrupted run
// resumes where it stopped. A shard k of n makes only the entries of the
// meshes k, k + n, k + 2n, ... (in the dataset's order): n processes with
// shards 0 .. n-1 write disjoint files, and together the cache one process
// makes, byte for byte (an entry depends on its mesh and the options alone).

#include <functional>
#include <string>

#include "pipeline/mesh_inputs.hpp"

namespace patchseg::pipeline {

struct PreprocessOptions {
  std::string dataset;        // dataset folder (MeshCNN, Maron et al. or generic layout)
  std::string out;            // cache folder: entries go to <out>/<split>/<name>.psc
  std::string split = "all";  // all, train or test
  MeshInputOptions inputs;
  // Where each stage adds its wall-clock time, summed over the meshes
  // (host/core/stage_timings.hpp); none when null. Must outlive the call.
  StageTimings* timings = nullptr;
  int shard = 0;   // this process's share: meshes i with i % shards == shard
  int shards = 1;  // processes sharing the dataset
};

// Meshes are preprocessed in parallel, one per OpenMP thread; the callbacks
// are called one at a time, on_mesh in the order the meshes finish.
struct PreprocessCallbacks {
  std::function<void(int meshes)> on_start;                         // before the first mesh (of the shard)
  std::function<void(const std::string& name, bool kept)> on_mesh;  // after each mesh
  std::function<void(const std::string& line)> on_message;          // an entry remade, and why
};

struct PreprocessSummary {
  int made = 0;  // entries computed
  int kept = 0;  // entries already current
};

// Throws InputError for a dataset without labelled meshes in the split or a
// mesh that cannot be read (every mesh of the shard is checked before any
// work), UsageError for a shard outside 0 .. shards - 1.
PreprocessSummary preprocess_dataset(const PreprocessOptions& options, const PreprocessCallbacks& callbacks = {});

// The preprocess options the model at `path` was trained on (preprocess
// --like): a cache to train or fine-tune a model like it on.
MeshInputOptions model_preprocess_options(const std::string& path);

}  // namespace patchseg::pipeline
