#include "pipeline/cache_sample_source.hpp"
#include <cmath>

#include <algorithm>
#include <chrono>
#include <cstring>

#include "host/core/error.hpp"
#include "host/core/fnv1a.hpp"

namespace patchseg::pipeline {

CacheSampleSource::CacheSampleSource(cl::DeviceContext& context, std::vector<CacheEntry> entries)
    : context_(&context), entries_(std::move(entries)), rasterizer_(context) {
  if (entries_.empty()) throw Error("cache sample source: no meshes");
  const CacheEntry& first = entries_.front();
  std::size_t rows = 0, samples = 0;
  for (const CacheEntry& e : entries_) {
    if (e.channel_names != first.channel_names || e.grids.resolution != first.grids.resolution) {
      throw Error("cache sample source: mesh " + e.name + " has other channels or resolution than " + first.name +
                  " (preprocess both with the same options)");
    }
    for (const std::int32_t v : e.grids.center_vertex) {
      if (v < 0 || v >= e.num_vertices) {
        throw Error("cache sample source: mesh " + e.name + " has a grid centred on vertex " + std::to_string(v) +
                    " of " + std::to_string(e.num_vertices));
      }
    }
    if (e.vertex_labels.size() != static_cast<std::size_t>(e.num_vertices)) {
      throw Error("cache sample source: mesh " + e.name + " has " + std::to_string(e.vertex_labels.size()) +
                  " vertex labels for " + std::to_string(e.num_vertices) + " vertices");
    }
    rows += static_cast<std::size_t>(e.num_vertices);
    samples += static_cast<std::size_t>(e.grids.num_grids);
  }
  const int channels = first.num_channels();
  sample_shape_ = {1, channels, first.grids.resolution, first.grids.resolution};
  std::vector<float> stacked;
  stacked.reserve(rows * channels);
  sample_mesh_.reserve(samples);
  for (std::size_t m = 0; m < entries_.size(); ++m) {
    first_sample_.push_back(sample_mesh_.size());
    first_row_.push_back(stacked.size() / channels);
    stacked.insert(stacked.end(), entries_[m].descriptors.begin(), entries_[m].descriptors.end());
    sample_mesh_.insert(sample_mesh_.end(), entries_[m].grids.num_grids, static_cast<std::uint32_t>(m));
  }
  rasterizer_.set_descriptors(stacked, channels);
  staging_.resolution = first.grids.resolution;
}

int CacheSampleSource::vertex_of(std::size_t id) const {
  const std::size_t mesh = mesh_of(id);
  return entries_[mesh].grids.center_vertex[id - first_sample_[mesh]];
}

int CacheSampleSource::label(std::size_t id) const {
  const CacheEntry& e = entries_[mesh_of(id)];
  return e.vertex_labels[vertex_of(id)] - 1;
}

void CacheSampleSource::batch(cl::DeviceContext& context, const std::vector<std::size_t>& ids, nn::Tensor& inputs,
                              std::vector<int>& labels) {
  if (&context != context_) throw Error("cache sample source: batch asked on another device");
  const auto start = std::chrono::steady_clock::now();
  const std::size_t cells = staging_.cells_per_grid() * 3;
  staging_.num_grids = static_cast<int>(ids.size());
  staging_.cell_vertices.resize(ids.size() * cells);
  staging_.cell_weights.resize(ids.size() * cells);
  staging_.center_vertex.resize(ids.size());
  labels.resize(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] >= size()) {
      throw Error("cache sample source: sample " + std::to_string(ids[i]) + " of " + std::to_string(size()));
    }
    const std::size_t mesh = mesh_of(ids[i]);
    const CacheEntry& e = entries_[mesh];
    const std::size_t grid = ids[i] - first_sample_[mesh];
    const int vertex = e.grids.center_vertex[grid];
    const auto shift = static_cast<std::int32_t>(first_row_[mesh]);
    const std::int32_t* src = e.grids.cell_vertices.data() + grid * cells;
    std::int32_t* dst = staging_.cell_vertices.data() + i * cells;
    for (std::size_t k = 0; k < cells; ++k) dst[k] = src[k] < 0 ? -1 : src[k] + shift;
    std::memcpy(staging_.cell_weights.data() + i * cells, e.grids.cell_weights.data() + grid * cells,
                cells * sizeof(float));
    staging_.center_vertex[i] = vertex + shift;
    labels[i] = e.vertex_labels[vertex] - 1;
  }
  const nn::Shape shape{static_cast<int>(ids.size()), sample_shape_.c, sample_shape_.h, sample_shape_.w};
  inputs.ensure(context, shape);
  rasterizer_.rasterize_batch(staging_, inputs.buffer());
  if (timings_) {
    context.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    timings_->add(Stage::kRaster, seconds);
    timed_batch_seconds_ += seconds;
  }
}

std::vector<CacheEntry> read_cache_split(const std::string& cache_dir, const std::string& split) {
  std::vector<CacheEntry> entries;
  for (const std::string& path : list_cache_entries(cache_dir, split)) {
    entries.push_back(read_cache_entry(path));
    const CacheEntry& e = entries.back();
    if (e.fingerprint != entries.front().fingerprint) {
      throw InputError(path, "made with other preprocess options than " + entries.front().name +
                                 " (rerun patchseg preprocess on the whole cache)");
    }
  }
  if (entries.empty()) throw InputError(cache_dir + "/" + split, "no cache entries (*.psc)");
  return entries;
}

bool in_validation_share(const std::string& name, double fraction, double offset) {
  if (!(fraction >= 0.0 && fraction < 1.0)) {
    throw Error("validation fraction must be in [0, 1), got " + std::to_string(fraction));
  }
  if (!(offset >= 0.0 && offset + fraction <= 1.0)) {
    throw Error("validation offset must be in [0, 1 - fraction], got " + std::to_string(offset));
  }
  // Rounded, so that fold bounds k/K written in decimal meet exactly.
  const auto first = static_cast<std::uint64_t>(std::llround(offset * 10000.0));
  const auto end = static_cast<std::uint64_t>(std::llround((offset + fraction) * 10000.0));
  const std::uint64_t bucket = fnv1a64(name.data(), name.size()) % 10000;
  return bucket >= first && bucket < end;
}

void split_validation(std::vector<CacheEntry>& entries, double fraction, double offset,
                      std::vector<CacheEntry>& validation) {
  in_validation_share("", fraction, offset);  // refuse a bad share even with no entries
  std::vector<CacheEntry> kept;
  for (CacheEntry& e : entries)
    (in_validation_share(e.name, fraction, offset) ? validation : kept).push_back(std::move(e));
  entries = std::move(kept);
}

}  // namespace patchseg::pipeline
