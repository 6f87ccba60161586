#pragma once
// One preprocessed mesh on disk: its descriptors, grid maps and vertex labels,
// so training reads grids instead of recomputing geodesics. The file is a
// binary container (host/core/binary_container.hpp; docs/CACHE.md gives it
// field by field) with magic "PSGCACHE":
//
//   JSON header  name, split, subset, mesh path, counts, channel names and
//                the options that produced the entry (its fingerprint)
//   arrays       descriptors f32 #V x C | cell_vertices i32 N x R x R x 3 |
//                cell_weights f32 N x R x R x 3 | center_vertex i32 N |
//                vertex_labels i32 #V (0 where unlabelled), each 64-byte aligned
//
// Version-1 entries (the unaligned layout of earlier releases) still load.

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/mesh_inputs.hpp"

namespace patchseg::pipeline {

// The version written: 2, the binary container; read: 1 and 2.
inline constexpr std::uint32_t kCacheFormatVersion = 2;

struct CacheEntry {
  std::string name;   // dataset entry name
  std::string split;  // "train" or "test"
  std::string subset;
  std::string mesh_path;
  std::string fingerprint;  // preprocess_fingerprint of the options used
  int num_vertices = 0;
  std::vector<std::string> channel_names;
  std::vector<float> descriptors;  // #V x C, row-major
  GridMaps grids;
  std::vector<std::int32_t> vertex_labels;  // #V, 1..8, 0 where unlabelled

  int num_channels() const { return static_cast<int>(channel_names.size()); }
};

// A canonical string of every option that changes the cached content; an
// entry made with other options is stale.
std::string preprocess_fingerprint(const MeshInputOptions& options);

// The options a fingerprint was made from (the inverse of
// preprocess_fingerprint for every field it holds; others keep their
// defaults). Throws patchseg::Error on a malformed fingerprint.
MeshInputOptions mesh_input_options_from_fingerprint(const std::string& fingerprint);

// The entry of one mesh's inputs and vertex labels (1..8, 0 where
// unlabelled), made with the options of `fingerprint`; the dataset's fields
// (name, split, subset, mesh path) are the caller's to fill.
CacheEntry make_cache_entry(const MeshInputs& inputs, const std::string& fingerprint,
                            const VertexData<int>& vertex_labels);

// Writes `entry` atomically (temporary file, then rename). Throws
// patchseg::Error when its arrays disagree with its counts.
void write_cache_entry(const std::string& path, const CacheEntry& entry);

// Reads and verifies an entry; throws InputError naming `path` and the
// problem (not a cache file, another format version, truncated, checksum
// mismatch, inconsistent counts).
CacheEntry read_cache_entry(const std::string& path);

// The entry files of one split, CACHE/<split>/*.psc, sorted by name. Throws
// InputError naming the folder when it does not exist.
std::vector<std::string> list_cache_entries(const std::string& cache_dir, const std::string& split);

}  // namespace patchseg::pipeline
