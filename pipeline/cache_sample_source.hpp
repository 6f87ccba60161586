#pragma once
// CacheSampleSource: the samples of preprocessed meshes (one per grid, i.e.
// per vertex of a cache entry, labelled with the body part of the grid's
// centre vertex), rasterized on the device batch by batch. The descriptor
// matrices of all meshes are uploaded once, stacked; each batch gathers its
// grid maps on the host (vertex indices shifted to the stacked rows) and one
// raster launch writes the batch tensor in place. An entry may also hold the
// grids of only some of its vertices (segmenting a large mesh in chunks).

#include <string>
#include <vector>

#include "host/core/stage_timings.hpp"
#include "host/raster/cl_raster.hpp"
#include "nn/sample_source.hpp"
#include "pipeline/preprocess_cache.hpp"

namespace patchseg::pipeline {

class CacheSampleSource final : public nn::SampleSource {
 public:
  // Takes the entries (all with the same channels and resolution; throws
  // patchseg::Error naming the first that differs). Sample ids run over the
  // entries' grids in order. Vertex labels 1..8 become classes 0..7;
  // unlabelled vertices (0) are samples with label -1.
  CacheSampleSource(cl::DeviceContext& context, std::vector<CacheEntry> entries);

  std::size_t size() const override { return sample_mesh_.size(); }
  nn::Shape sample_shape() const override { return sample_shape_; }
  int label(std::size_t id) const override;
  void batch(cl::DeviceContext& context, const std::vector<std::size_t>& ids, nn::Tensor& inputs,
             std::vector<int>& labels) override;

  // From now on each batch() waits for its rasterization to finish on the
  // device and adds its time to Stage::kRaster of `timings` (and to
  // timed_batch_seconds()), so that it is not counted in the forward pass.
  void time_batches(StageTimings* timings) { timings_ = timings; }
  double timed_batch_seconds() const { return timed_batch_seconds_; }

  const std::vector<CacheEntry>& entries() const { return entries_; }
  // The entry and centre vertex of sample `id`.
  std::size_t mesh_of(std::size_t id) const { return sample_mesh_.at(id); }
  int vertex_of(std::size_t id) const;

 private:
  cl::DeviceContext* context_;
  std::vector<CacheEntry> entries_;
  std::vector<std::size_t> first_sample_;   // per entry: its first sample id
  std::vector<std::size_t> first_row_;      // per entry: its first stacked descriptor row
  std::vector<std::uint32_t> sample_mesh_;  // per sample: its entry
  nn::Shape sample_shape_;
  ClRasterizer rasterizer_;
  GridMaps staging_;
  StageTimings* timings_ = nullptr;
  double timed_batch_seconds_ = 0;
};

// Reads every entry of CACHE/<split> (see list_cache_entries), checking
// that they share one fingerprint; throws InputError naming the odd file.
std::vector<CacheEntry> read_cache_split(const std::string& cache_dir, const std::string& split);

// Splits `entries` into training and validation meshes: a mesh goes to
// validation when the FNV-1a hash of its name, mod 10000, lies in
// [offset, offset + fraction) * 10000, so the choice is stable when meshes
// are added, and offsets k/K with fraction 1/K give K disjoint folds.
void split_validation(std::vector<CacheEntry>& entries, double fraction, double offset,
                      std::vector<CacheEntry>& validation);
// The rule for one name (fraction and offset as checked by split_validation).
bool in_validation_share(const std::string& name, double fraction, double offset);

}  // namespace patchseg::pipeline
