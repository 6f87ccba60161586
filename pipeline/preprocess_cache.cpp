#include "pipeline/preprocess_cache.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <utility>

#include "host/core/binary_container.hpp"
#include "host/core/error.hpp"
#include "host/core/json_integer.hpp"
#include "host/core/json_problem.hpp"
#include "host/core/named_values.hpp"

namespace patchseg::pipeline {
namespace {

// The names a cache's options record (longer than the command line's, and fixed by the format).
constexpr NamedValue<HarmonicWeights> kCachedWeightNames[] = {
    {HarmonicWeights::kCotangent, "cotangent"},
    {HarmonicWeights::kIntrinsicDelaunay, "intrinsic_delaunay"},
    {HarmonicWeights::kCotangentThenIntrinsicDelaunay, "cotangent_then_intrinsic_delaunay"}};

std::string weights_name(HarmonicWeights weights) { return name_of(kCachedWeightNames, weights); }

HarmonicWeights weights_from_name(const std::string& name) {
  return value_named(kCachedWeightNames, name, "map weights");
}

// The counts a header gives, and the array lengths they make.
struct EntryCounts {
  std::uint64_t vertices = 0, channels = 0, grids = 0, resolution = 0;

  std::uint64_t descriptors() const { return product(vertices, channels); }
  std::uint64_t corners() const { return product(product(grids, resolution), product(resolution, 3)); }

  // a x b; throws patchseg::Error when it does not fit 64 bits.
  static std::uint64_t product(std::uint64_t a, std::uint64_t b) {
    if (a != 0 && b > UINT64_MAX / a) throw Error("the header's counts overflow");
    return a * b;
  }
};

EntryCounts counts_from_header(const nlohmann::json& header) {
  const auto vertices = json_integer_at<int>(header, "vertices");
  const auto grids = json_integer_at<int>(header, "grids");
  const auto resolution = json_integer_at<int>(header, "resolution");
  if (vertices < 0 || grids < 0 || resolution < 1) throw Error("negative counts in the header");
  const nlohmann::json& channels = header.at("channel_names");
  if (!channels.is_array()) throw Error("\"channel_names\" is not a list");
  return {static_cast<std::uint64_t>(vertices), channels.size(), static_cast<std::uint64_t>(grids),
          static_cast<std::uint64_t>(resolution)};
}

constexpr const char* kDescriptors = "descriptors";
constexpr const char* kCellVertices = "cell_vertices";
constexpr const char* kCellWeights = "cell_weights";
constexpr const char* kCenterVertex = "center_vertex";
constexpr const char* kVertexLabels = "vertex_labels";

// Version 1 stores the five arrays back to back, in this order, without padding.
std::vector<ContainerArray> version1_arrays(const nlohmann::json& header, std::uint64_t payload_bytes) {
  const EntryCounts k = counts_from_header(header);
  std::vector<ContainerArray> arrays;
  std::uint64_t offset = 0;
  const auto next = [&](const char* name, ContainerElement type, std::uint64_t count) {
    static_assert(sizeof(float) == sizeof(std::int32_t));
    if (count > (payload_bytes - offset) / sizeof(float)) throw Error(std::string("payload too short for the ") + name);
    arrays.push_back({name, type, count, offset});
    offset += count * sizeof(float);
  };
  next(kDescriptors, ContainerElement::kFloat32, k.descriptors());
  next(kCellVertices, ContainerElement::kInt32, k.corners());
  next(kCellWeights, ContainerElement::kFloat32, k.corners());
  next(kCenterVertex, ContainerElement::kInt32, k.grids);
  next(kVertexLabels, ContainerElement::kInt32, k.vertices);
  if (offset != payload_bytes) throw Error("payload longer than its header's counts");
  return arrays;
}

const ContainerFormat& cache_format() {
  static const ContainerFormat format{
      {'P', 'S', 'G', 'C', 'A', 'C', 'H', 'E'}, "cache entry", kCacheFormatVersion, version1_arrays};
  return format;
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
  if (d.curvature.taubin_steps > 0) fingerprint["curvature_taubin_steps"] = d.curvature.taubin_steps;
  if (options.taubin_steps > 0) fingerprint["taubin_steps"] = options.taubin_steps;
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
    d.curvature.taubin_steps = j.value("curvature_taubin_steps", 0);
    options.taubin_steps = j.value("taubin_steps", 0);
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
    throw Error(std::string("malformed preprocess options: ") + json_problem(e));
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

CacheEntry make_cache_entry(const MeshInputs& inputs, const std::string& fingerprint,
                            const VertexData<int>& vertex_labels) {
  CacheEntry entry;
  entry.fingerprint = fingerprint;
  entry.num_vertices = static_cast<int>(inputs.descriptors.values.rows());
  entry.channel_names = inputs.descriptors.channel_names;
  entry.descriptors.assign(inputs.descriptors.values.data(),
                           inputs.descriptors.values.data() + inputs.descriptors.values.size());
  entry.grids = inputs.grids;
  entry.vertex_labels.assign(vertex_labels.begin(), vertex_labels.end());
  return entry;
}

void write_cache_entry(const std::string& path, const CacheEntry& entry) {
  const std::size_t v = entry.num_vertices, c = entry.channel_names.size();
  const std::size_t n = entry.grids.num_grids, cells = entry.grids.cells_per_grid();
  if (entry.descriptors.size() != v * c || entry.grids.cell_vertices.size() != n * cells * 3 ||
      entry.grids.cell_weights.size() != n * cells * 3 || entry.grids.center_vertex.size() != n ||
      entry.vertex_labels.size() != v)
    throw Error("cache entry " + entry.name + ": array sizes disagree with its counts");

  nlohmann::json header = {{"name", entry.name},
                           {"split", entry.split},
                           {"subset", entry.subset},
                           {"mesh_path", entry.mesh_path},
                           {"fingerprint", entry.fingerprint},
                           {"vertices", entry.num_vertices},
                           {"channel_names", entry.channel_names},
                           {"resolution", entry.grids.resolution},
                           {"grids", entry.grids.num_grids}};
  BinaryContainerWriter writer(std::move(header));
  writer.add_array(kDescriptors, entry.descriptors.data(), entry.descriptors.size());
  writer.add_array(kCellVertices, entry.grids.cell_vertices.data(), entry.grids.cell_vertices.size());
  writer.add_array(kCellWeights, entry.grids.cell_weights.data(), entry.grids.cell_weights.size());
  writer.add_array(kCenterVertex, entry.grids.center_vertex.data(), entry.grids.center_vertex.size());
  writer.add_array(kVertexLabels, entry.vertex_labels.data(), entry.vertex_labels.size());
  writer.write(path, cache_format());
}

CacheEntry read_cache_entry(const std::string& path) {
  const BinaryContainer file = BinaryContainer::read(path, cache_format());
  CacheEntry entry;
  EntryCounts k;
  try {
    const nlohmann::json& header = file.header();
    entry.name = header.at("name").get<std::string>();
    entry.split = header.at("split").get<std::string>();
    entry.subset = header.at("subset").get<std::string>();
    entry.mesh_path = header.at("mesh_path").get<std::string>();
    entry.fingerprint = header.at("fingerprint").get<std::string>();
    entry.num_vertices = json_integer_at<int>(header, "vertices");
    entry.channel_names = header.at("channel_names").get<std::vector<std::string>>();
    entry.grids.resolution = json_integer_at<int>(header, "resolution");
    entry.grids.num_grids = json_integer_at<int>(header, "grids");
    k = counts_from_header(header);
    // Checked before any array is copied, so that the counts cannot overflow below.
    k.descriptors();
    k.corners();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed header: ") + json_problem(e));
  } catch (const Error& e) {
    throw InputError(path, std::string("malformed header: ") + e.what());
  }
  // Each array of the length the header's counts give.
  const auto expect = [&](const char* name, std::uint64_t count) {
    const ContainerArray* a = file.find(name);
    if (a == nullptr) throw InputError(path, std::string("no ") + name + " array in the cache entry");
    if (a->count != count) {
      throw InputError(path, std::string("the ") + name + " array has " + std::to_string(a->count) +
                                 " values, the header's counts make " + std::to_string(count));
    }
    return name;
  };
  entry.descriptors = file.float_array(expect(kDescriptors, k.descriptors()));
  entry.grids.cell_vertices = file.int32_array(expect(kCellVertices, k.corners()));
  entry.grids.cell_weights = file.float_array(expect(kCellWeights, k.corners()));
  entry.grids.center_vertex = file.int32_array(expect(kCenterVertex, k.grids));
  entry.vertex_labels = file.int32_array(expect(kVertexLabels, k.vertices));
  for (std::int32_t vertex : entry.grids.cell_vertices)
    if (vertex < -1 || vertex >= entry.num_vertices)
      throw InputError(
          path, "a grid cell names vertex " + std::to_string(vertex) + " of " + std::to_string(entry.num_vertices));
  return entry;
}

}  // namespace patchseg::pipeline
