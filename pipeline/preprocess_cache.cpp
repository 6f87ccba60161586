#include "pipeline/preprocess_cache.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/named_values.hpp"
#include "host/core/json_integer.hpp"
#include "host/core/fnv1a.hpp"

namespace patchseg::pipeline {
namespace {

static_assert(std::endian::native == std::endian::little, "the cache format is little-endian");

constexpr char kMagic[8] = {'P', 'S', 'G', 'C', 'A', 'C', 'H', 'E'};
constexpr std::size_t kPreambleBytes = 8 + 4 + 4 + 8 + 8 + 8;

// The names a cache's options record (longer than the command line's, and fixed by the format).
constexpr NamedValue<HarmonicWeights> kCachedWeightNames[] = {
    {HarmonicWeights::kCotangent, "cotangent"},
    {HarmonicWeights::kIntrinsicDelaunay, "intrinsic_delaunay"},
    {HarmonicWeights::kCotangentThenIntrinsicDelaunay, "cotangent_then_intrinsic_delaunay"}};

std::string weights_name(HarmonicWeights weights) { return name_of(kCachedWeightNames, weights); }

HarmonicWeights weights_from_name(const std::string& name) {
  return value_named(kCachedWeightNames, name, "map weights");
}

template <typename T>
void append(std::string& bytes, const T* data, std::size_t count) {
  bytes.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

// Reads `count` values of T at `offset` of the payload, advancing it.
template <typename T>
std::vector<T> take(const std::string& payload, std::size_t& offset, std::size_t count, const std::string& path,
                    const char* what) {
  if (count > (payload.size() - offset) / sizeof(T))
    throw InputError(path, std::string("payload too short for the ") + what);
  std::vector<T> values(count);
  // memcpy from or to the null data() of an empty vector is undefined.
  if (count != 0) std::memcpy(values.data(), payload.data() + offset, count * sizeof(T));
  offset += count * sizeof(T);
  return values;
}

}  // namespace

std::string preprocess_fingerprint(const MeshInputOptions& options) {
  const auto& d = options.descriptors;
  const auto& g = options.grids;
  nlohmann::json fingerprint = {
      {"feature_set", FeatureSet::parse(d.feature_set).letters()},
      {"eigenpairs", d.spectrum.num_eigenpairs},
      {"wks_energies", d.wks.num_energies},
      {"agd_sources", d.agd.num_sources},
      {"normalize", d.normalize},
      {"normalization", normalization_mode_name(d.normalization.mode)},
      {"clip", d.normalization.clip_fraction},
      {"m", g.patch.area_divisor},
      {"weights", weights_name(g.harmonic.weights)},
      {"max_harmonic_flips", g.max_harmonic_flips},
      {"force_polar", g.force_polar},
      {"resolution", g.grid.resolution},
  };
  // Recorded only when they differ from what caches and models made before
  // these options used, so those keep their fingerprint (and their meaning).
  if (d.curvature.smoothing_length > 0.0) fingerprint["curvature_smoothing"] = d.curvature.smoothing_length;
  if (g.alignment.angle_reference != FlowAngleReference::kFirstEdge) {
    fingerprint["flow_angles"] = to_string(g.alignment.angle_reference);
  }
  return fingerprint.dump();
}

MeshInputOptions mesh_input_options_from_fingerprint(const std::string& fingerprint) {
  MeshInputOptions options;
  try {
    const nlohmann::json j = nlohmann::json::parse(fingerprint);
    auto& d = options.descriptors;
    auto& g = options.grids;
    d.feature_set = j.at("feature_set").get<std::string>();
    d.spectrum.num_eigenpairs = json_integer_at<int>(j, "eigenpairs");
    d.wks.num_energies = json_integer_at<int>(j, "wks_energies");
    d.agd.num_sources = json_integer_at<int>(j, "agd_sources");
    d.normalize = j.at("normalize").get<bool>();
    // Entries and models made before the normalization became an option used min-max.
    d.normalization.mode = parse_normalization_mode(j.value("normalization", std::string("minmax")));
    d.normalization.clip_fraction = j.value("clip", 0.0);
    d.curvature.smoothing_length = j.value("curvature_smoothing", 0.0);
    try {
      g.alignment.angle_reference =
          parse_flow_angle_reference(j.value("flow_angles", std::string(to_string(FlowAngleReference::kFirstEdge))));
    } catch (const Error& e) {
      throw Error(std::string("\"flow_angles\" in preprocess options: ") + e.what());
    }
    g.patch.area_divisor = j.at("m").get<double>();
    g.harmonic.weights = weights_from_name(j.at("weights").get<std::string>());
    g.max_harmonic_flips = json_integer_at<int>(j, "max_harmonic_flips");
    g.force_polar = j.at("force_polar").get<bool>();
    g.grid.resolution = json_integer_at<int>(j, "resolution");
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("malformed preprocess options: ") + e.what());
  } catch (const Error& e) {
    throw Error(std::string("malformed preprocess options: ") + e.what());
  }
  FeatureSet::parse(options.descriptors.feature_set);  // validates the letters
  return options;
}

std::vector<std::string> list_cache_entries(const std::string& cache_dir, const std::string& split) {
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(cache_dir) / split;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw InputError(folder.string(), "no " + split + " split in this cache (run patchseg preprocess)");
  }
  std::vector<std::string> files;
  for (const auto& item : fs::directory_iterator(folder)) {
    if (item.is_regular_file() && item.path().extension() == ".psc") files.push_back(item.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

void write_cache_entry(const std::string& path, const CacheEntry& entry) {
  const std::size_t v = entry.num_vertices, c = entry.channel_names.size();
  const std::size_t n = entry.grids.num_grids, cells = entry.grids.cells_per_grid();
  if (entry.descriptors.size() != v * c || entry.grids.cell_vertices.size() != n * cells * 3 ||
      entry.grids.cell_weights.size() != n * cells * 3 || entry.grids.center_vertex.size() != n ||
      entry.vertex_labels.size() != v)
    throw Error("cache entry " + entry.name + ": array sizes disagree with its counts");

  const nlohmann::json header = {{"name", entry.name},
                                 {"split", entry.split},
                                 {"subset", entry.subset},
                                 {"mesh_path", entry.mesh_path},
                                 {"fingerprint", entry.fingerprint},
                                 {"vertices", entry.num_vertices},
                                 {"channel_names", entry.channel_names},
                                 {"resolution", entry.grids.resolution},
                                 {"grids", entry.grids.num_grids}};
  const std::string header_text = header.dump();
  std::string payload;
  append(payload, entry.descriptors.data(), entry.descriptors.size());
  append(payload, entry.grids.cell_vertices.data(), entry.grids.cell_vertices.size());
  append(payload, entry.grids.cell_weights.data(), entry.grids.cell_weights.size());
  append(payload, entry.grids.center_vertex.data(), entry.grids.center_vertex.size());
  append(payload, entry.vertex_labels.data(), entry.vertex_labels.size());

  const std::uint64_t header_bytes = header_text.size(), payload_bytes = payload.size();
  const std::uint64_t checksum = fnv1a64(payload.data(), payload.size(), fnv1a64(header_text.data(), header_bytes));
  const std::uint32_t version = kCacheFormatVersion, reserved = 0;
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out.write(kMagic, 8);
        out.write(reinterpret_cast<const char*>(&version), 4);
        out.write(reinterpret_cast<const char*>(&reserved), 4);
        out.write(reinterpret_cast<const char*>(&header_bytes), 8);
        out.write(reinterpret_cast<const char*>(&payload_bytes), 8);
        out.write(reinterpret_cast<const char*>(&checksum), 8);
        out << header_text << payload;
      },
      true);
}

CacheEntry read_cache_entry(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, "cannot read the cache entry: " + ec.message());
  if (size < kPreambleBytes) throw InputError(path, "truncated: shorter than a cache preamble");
  std::ifstream in(path, std::ios::binary);
  std::string preamble(kPreambleBytes, '\0');
  in.read(preamble.data(), kPreambleBytes);
  if (std::memcmp(preamble.data(), kMagic, 8) != 0) throw InputError(path, "not a PatchSeg cache entry");
  std::uint32_t version = 0;
  std::uint64_t header_bytes = 0, payload_bytes = 0, checksum = 0;
  std::memcpy(&version, preamble.data() + 8, 4);
  std::memcpy(&header_bytes, preamble.data() + 16, 8);
  std::memcpy(&payload_bytes, preamble.data() + 24, 8);
  std::memcpy(&checksum, preamble.data() + 32, 8);
  if (version != kCacheFormatVersion)
    throw InputError(path, "cache format version " + std::to_string(version) + ", this build reads version " +
                               std::to_string(kCacheFormatVersion) + " (run preprocess again)");
  if (header_bytes > size || payload_bytes > size || kPreambleBytes + header_bytes + payload_bytes != size)
    throw InputError(path, "truncated or padded: the preamble declares " +
                               std::to_string(kPreambleBytes + header_bytes + payload_bytes) + " bytes, the file has " +
                               std::to_string(size));
  std::string header_text(header_bytes, '\0'), payload(payload_bytes, '\0');
  in.read(header_text.data(), static_cast<std::streamsize>(header_bytes));
  in.read(payload.data(), static_cast<std::streamsize>(payload_bytes));
  if (!in) throw InputError(path, "read error");
  if (fnv1a64(payload.data(), payload.size(), fnv1a64(header_text.data(), header_text.size())) != checksum)
    throw InputError(path, "checksum mismatch: the file is corrupt");

  CacheEntry entry;
  try {
    const nlohmann::json header = nlohmann::json::parse(header_text);
    entry.name = header.at("name").get<std::string>();
    entry.split = header.at("split").get<std::string>();
    entry.subset = header.at("subset").get<std::string>();
    entry.mesh_path = header.at("mesh_path").get<std::string>();
    entry.fingerprint = header.at("fingerprint").get<std::string>();
    entry.num_vertices = json_integer_at<int>(header, "vertices");
    entry.channel_names = header.at("channel_names").get<std::vector<std::string>>();
    entry.grids.resolution = json_integer_at<int>(header, "resolution");
    entry.grids.num_grids = json_integer_at<int>(header, "grids");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed header: ") + e.what());
  } catch (const Error& e) {
    throw InputError(path, std::string("malformed header: ") + e.what());
  }
  if (entry.num_vertices < 0 || entry.grids.num_grids < 0 || entry.grids.resolution < 1)
    throw InputError(path, "negative counts in the header");
  const std::size_t v = entry.num_vertices, c = entry.channel_names.size();
  const std::size_t n = entry.grids.num_grids, cells = entry.grids.cells_per_grid();
  // Checked before multiplying, so that a huge resolution cannot wrap n x R x R x 3 around.
  if (n != 0 && cells > payload.size() / (3 * n))
    throw InputError(path, "payload too short for " + std::to_string(n) + " grids of resolution " +
                               std::to_string(entry.grids.resolution));
  std::size_t offset = 0;
  entry.descriptors = take<float>(payload, offset, v * c, path, "descriptors");
  entry.grids.cell_vertices = take<std::int32_t>(payload, offset, n * cells * 3, path, "cell vertices");
  entry.grids.cell_weights = take<float>(payload, offset, n * cells * 3, path, "cell weights");
  entry.grids.center_vertex = take<std::int32_t>(payload, offset, n, path, "centre vertices");
  entry.vertex_labels = take<std::int32_t>(payload, offset, v, path, "vertex labels");
  if (offset != payload.size()) throw InputError(path, "payload longer than its header's counts");
  for (std::int32_t vertex : entry.grids.cell_vertices)
    if (vertex < -1 || vertex >= entry.num_vertices)
      throw InputError(path, "a grid cell names vertex " + std::to_string(vertex) + " of " +
                                 std::to_string(entry.num_vertices));
  return entry;
}

}  // namespace patchseg::pipeline
