#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "host/core/error.hpp"
#include "host/core/fnv1a.hpp"
#include "host/mesh/mannequin.hpp"
#include "pipeline/preprocess_cache.hpp"
#include "tests/support/temp_path.hpp"

using namespace patchseg;
using namespace patchseg::pipeline;

namespace {

// A coarse mannequin keeps the geodesics and the spectrum fast.
const Mannequin& figure() {
  static const Mannequin coarse = make_mannequin({.seed = 5, .cell_size = 0.07});
  return coarse;
}

MeshInputOptions small_options() {
  MeshInputOptions options;
  options.descriptors.spectrum.num_eigenpairs = 40;
  options.descriptors.agd.num_sources = 8;
  options.grids.patch.area_divisor = 50;
  options.grids.grid.resolution = 8;
  return options;
}

CacheEntry make_entry(const MeshInputOptions& options) {
  const MeshInputs inputs = compute_mesh_inputs(figure().mesh, options);
  CacheEntry entry;
  entry.name = "mannequin_5";
  entry.split = "train";
  entry.subset = "synthetic";
  entry.mesh_path = "generated";
  entry.fingerprint = preprocess_fingerprint(options);
  entry.num_vertices = figure().mesh.num_vertices();
  entry.channel_names = inputs.descriptors.channel_names;
  entry.descriptors.assign(inputs.descriptors.values.data(),
                           inputs.descriptors.values.data() + inputs.descriptors.values.size());
  entry.grids = inputs.grids;
  entry.vertex_labels.assign(figure().vertex_labels.begin(), figure().vertex_labels.end());
  return entry;
}

std::string cache_temp_path(const std::string& name) {
  return patchseg::testing::temp_path("patchseg_preprocess_cache_test", name).string();
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

}  // namespace

TEST_CASE("mesh inputs have one grid per vertex and the 31 channels", "[pipeline]") {
  const MeshInputs inputs = compute_mesh_inputs(figure().mesh, small_options());
  CHECK(inputs.descriptors.num_channels() == 31);
  CHECK(inputs.grids.num_grids == figure().mesh.num_vertices());
  CHECK(inputs.grids.resolution == 8);
  // Every grid of a closed mesh covers cells, and its cells name real vertices.
  int covered = 0;
  for (std::size_t i = 0; i < inputs.grids.cell_vertices.size(); i += 3) covered += inputs.grids.cell_vertices[i] >= 0;
  CHECK(covered > static_cast<int>(inputs.grids.cell_vertices.size() / 3 * 0.8));
}

TEST_CASE("a cache entry round-trips bit for bit", "[pipeline]") {
  const CacheEntry entry = make_entry(small_options());
  const std::string path = cache_temp_path("roundtrip.psc");
  write_cache_entry(path, entry);
  const CacheEntry back = read_cache_entry(path);
  CHECK(back.name == entry.name);
  CHECK(back.fingerprint == entry.fingerprint);
  CHECK(back.channel_names == entry.channel_names);
  CHECK(back.descriptors == entry.descriptors);
  CHECK(back.grids.cell_vertices == entry.grids.cell_vertices);
  CHECK(back.grids.cell_weights == entry.grids.cell_weights);
  CHECK(back.grids.center_vertex == entry.grids.center_vertex);
  CHECK(back.vertex_labels == entry.vertex_labels);
  std::filesystem::remove(path);
}

TEST_CASE("a cache entry without vertices or grids round-trips", "[pipeline]") {
  // Every array is empty: reading them back must not touch their (null) data.
  CacheEntry entry;
  entry.name = "empty";
  entry.fingerprint = preprocess_fingerprint(small_options());
  entry.grids.resolution = 32;
  const std::string path = cache_temp_path("empty.psc");
  write_cache_entry(path, entry);
  const CacheEntry back = read_cache_entry(path);
  CHECK(back.num_vertices == 0);
  CHECK(back.grids.num_grids == 0);
  CHECK(back.descriptors.empty());
  CHECK(back.grids.cell_vertices.empty());
  CHECK(back.vertex_labels.empty());
  std::filesystem::remove(path);
}

TEST_CASE("damaged cache entries fail with the file and the problem", "[pipeline]") {
  const std::string path = cache_temp_path("damaged.psc");
  write_cache_entry(path, make_entry(small_options()));
  const std::string good = read_bytes(path);
  const auto expect_error = [&](const std::string& bytes, const std::string& fragment) {
    write_bytes(path, bytes);
    INFO(fragment);
    CHECK_THROWS_WITH(read_cache_entry(path), Catch::Contains(path) && Catch::Contains(fragment));
  };
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  expect_error(flipped, "checksum mismatch");
  expect_error(good.substr(0, good.size() - 1), "truncated");
  expect_error(good.substr(0, 20), "truncated");
  expect_error(good + "x", "1 unexpected trailing bytes");
  std::string other_version = good;
  other_version[8] = 9;
  expect_error(other_version, "format version 9");
  expect_error("not a cache file at all, but long enough to have a preamble", "not a PatchSeg cache entry");
  std::filesystem::remove(path);
  CHECK_THROWS_AS(read_cache_entry(path), InputError);
}

TEST_CASE("a version-1 cache entry of the previous release still loads", "[pipeline]") {
  // Written by the release before the binary container: patchseg preprocess
  // --dataset tests/data/datasets/meshcnn --m 4 --resolution 4, train/tetra.psc.
  const std::string v1 = std::string(PATCHSEG_TEST_DATA) + "/v1/tetra.psc";
  const std::string bytes = read_bytes(v1);
  REQUIRE(bytes.size() > 40);
  REQUIRE(bytes[8] == 1);  // format version 1
  const CacheEntry entry = read_cache_entry(v1);
  CHECK(entry.name == "tetra");
  CHECK(entry.split == "train");
  CHECK(entry.num_vertices == 4);
  CHECK(entry.grids.resolution == 4);
  CHECK(entry.grids.num_grids == 4);
  CHECK(entry.num_channels() == 31);
  CHECK(mesh_input_options_from_fingerprint(entry.fingerprint).grids.grid.resolution == 4);
  CHECK(mesh_input_options_from_fingerprint(entry.fingerprint).grids.patch.area_divisor == 4);
  // Version 1 stores the arrays back to back after the header: read in that
  // order, they are the file's payload, byte for byte.
  std::uint64_t header_bytes = 0;
  std::memcpy(&header_bytes, bytes.data() + 16, 8);
  std::string arrays;
  const auto add = [&arrays](const auto& values) {
    arrays.append(reinterpret_cast<const char*>(values.data()), values.size() * 4);
  };
  add(entry.descriptors);
  add(entry.grids.cell_vertices);
  add(entry.grids.cell_weights);
  add(entry.grids.center_vertex);
  add(entry.vertex_labels);
  CHECK(arrays == bytes.substr(40 + header_bytes));
  for (const std::int32_t label : entry.vertex_labels) CHECK((label >= 0 && label <= 8));

  // Written again, it is a current-version entry with the same content.
  const std::string path = cache_temp_path("from_v1.psc");
  write_cache_entry(path, entry);
  CHECK(read_bytes(path)[8] == static_cast<char>(kCacheFormatVersion));
  const CacheEntry back = read_cache_entry(path);
  CHECK(back.fingerprint == entry.fingerprint);
  CHECK(back.channel_names == entry.channel_names);
  CHECK(back.descriptors == entry.descriptors);
  CHECK(back.grids.cell_vertices == entry.grids.cell_vertices);
  CHECK(back.grids.cell_weights == entry.grids.cell_weights);
  CHECK(back.grids.center_vertex == entry.grids.center_vertex);
  CHECK(back.vertex_labels == entry.vertex_labels);
  std::filesystem::remove(path);
}

TEST_CASE("a version-1 cache entry whose counts disagree with its payload fails", "[pipeline]") {
  const std::string bytes = read_bytes(std::string(PATCHSEG_TEST_DATA) + "/v1/tetra.psc");
  const std::string path = cache_temp_path("v1_damaged.psc");
  write_bytes(path, bytes.substr(0, bytes.size() - 4));
  CHECK_THROWS_WITH(read_cache_entry(path), Catch::Contains(path) && Catch::Contains("truncated"));
  // One vertex more in a re-sealed header: the payload is too short for the labels.
  std::uint64_t header_bytes = 0;
  std::memcpy(&header_bytes, bytes.data() + 16, 8);
  nlohmann::json header = nlohmann::json::parse(bytes.substr(40, header_bytes));
  header["vertices"] = 5;
  const std::string text = header.dump();
  std::string b = bytes.substr(0, 40) + text + bytes.substr(40 + header_bytes);
  const std::uint64_t new_header_bytes = text.size();
  std::memcpy(b.data() + 16, &new_header_bytes, 8);
  const std::uint64_t hash = fnv1a64(b.data() + 40, b.size() - 40);
  std::memcpy(b.data() + 32, &hash, 8);
  write_bytes(path, b);
  CHECK_THROWS_WITH(read_cache_entry(path), Catch::Contains(path) && Catch::Contains("payload too short"));
  std::filesystem::remove(path);
}

TEST_CASE("the fingerprint changes with every option that changes the content", "[pipeline]") {
  const MeshInputOptions base = small_options();
  MeshInputOptions other = base;
  other.grids.patch.area_divisor = 30;
  CHECK(preprocess_fingerprint(base) != preprocess_fingerprint(other));
  other = base;
  other.descriptors.feature_set = "SWCA";
  CHECK(preprocess_fingerprint(base) != preprocess_fingerprint(other));
  other = base;
  other.grids.harmonic.weights = HarmonicWeights::kCotangent;
  CHECK(preprocess_fingerprint(base) != preprocess_fingerprint(other));
  other = base;
  other.descriptors.normalization.mode = NormalizationMode::robust;
  CHECK(preprocess_fingerprint(base) != preprocess_fingerprint(other));
  other = base;
  other.descriptors.normalization.clip_fraction = 0.01;
  CHECK(preprocess_fingerprint(base) != preprocess_fingerprint(other));
  other = base;
  other.taubin_steps = 5;
  CHECK(preprocess_fingerprint(base) != preprocess_fingerprint(other));
  CHECK(mesh_input_options_from_fingerprint(preprocess_fingerprint(other)).taubin_steps == 5);
  other = base;
  other.descriptors.curvature.taubin_steps = 3;
  CHECK(preprocess_fingerprint(base) != preprocess_fingerprint(other));
  CHECK(mesh_input_options_from_fingerprint(preprocess_fingerprint(other)).descriptors.curvature.taubin_steps == 3);
  other = base;
  other.descriptors.feature_set = "cwa";  // the same set, spelled otherwise
  CHECK(preprocess_fingerprint(base) == preprocess_fingerprint(other));
}

TEST_CASE("the options read back from a fingerprint make the same fingerprint", "[pipeline]") {
  MeshInputOptions options = small_options();
  options.descriptors.normalization.mode = NormalizationMode::robust;
  options.grids.patch.area_divisor = 75;
  const std::string fingerprint = preprocess_fingerprint(options);
  CHECK(preprocess_fingerprint(mesh_input_options_from_fingerprint(fingerprint)) == fingerprint);
  // Fingerprints written before the normalization was recorded mean min-max.
  auto older = nlohmann::json::parse(fingerprint);
  older.erase("normalization");
  older.erase("clip");
  older.erase("flow_angles");
  const MeshInputOptions read = mesh_input_options_from_fingerprint(older.dump());
  CHECK(read.descriptors.normalization.mode == NormalizationMode::min_max);
  CHECK(read.descriptors.normalization.clip_fraction == 0.0);
  // Older fingerprints mean first-edge flow angles; new ones say wedge centre.
  CHECK(read.grids.alignment.angle_reference == FlowAngleReference::kFirstEdge);
  CHECK(nlohmann::json::parse(fingerprint).at("flow_angles") == "wedge-centre");
  auto unknown = nlohmann::json::parse(fingerprint);
  unknown["flow_angles"] = "sideways";
  CHECK_THROWS_WITH(mesh_input_options_from_fingerprint(unknown.dump()), Catch::Contains("flow_angles"));
  // Curvature smoothing is recorded only when on, so older caches keep matching.
  CHECK(fingerprint.find("curvature_smoothing") == std::string::npos);
  CHECK(read.descriptors.curvature.smoothing_length == 0.0);
  options.descriptors.curvature.smoothing_length = 0.05;
  const std::string smoothed = preprocess_fingerprint(options);
  CHECK(smoothed != fingerprint);
  CHECK(mesh_input_options_from_fingerprint(smoothed).descriptors.curvature.smoothing_length == 0.05);
  CHECK_THROWS_AS(mesh_input_options_from_fingerprint("{\"m\": 50}"), Error);
  // A count must be an integer that fits: 1e300 once made an undefined cast.
  for (const double bad : {1e300, 2.5, -1e300}) {
    auto wrong = nlohmann::json::parse(fingerprint);
    wrong["eigenpairs"] = bad;
    CHECK_THROWS_WITH(mesh_input_options_from_fingerprint(wrong.dump()), Catch::Contains("\"eigenpairs\""));
  }
}
