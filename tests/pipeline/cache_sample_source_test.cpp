#include "pipeline/cache_sample_source.hpp"
#include <algorithm>
#include <set>

#include "host/core/error.hpp"
#include "host/mesh/mannequin.hpp"
#include "host/raster/reference_raster.hpp"
#include "pipeline/mesh_inputs.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg;
using namespace patchseg::pipeline;
using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

// A coarse mannequin's inputs as a cache entry (8 x 8 grids keep it small).
CacheEntry mannequin_entry(std::uint64_t seed, const std::string& name) {
  MannequinOptions m;
  m.seed = seed;
  m.cell_size = 0.12;
  const Mannequin figure = make_mannequin(m);
  MeshInputOptions options;
  options.grids.patch.area_divisor = 50;
  options.grids.grid.resolution = 8;
  const MeshInputs inputs = compute_mesh_inputs(figure.mesh, options);
  CacheEntry e = make_cache_entry(inputs, preprocess_fingerprint(options), figure.vertex_labels);
  e.name = name;
  return e;
}

}  // namespace

TEST_CASE("cache sample source batches equal the reference rasterizer across meshes", "[pipeline][cache]") {
  std::vector<CacheEntry> entries = {mannequin_entry(1, "a"), mannequin_entry(2, "b")};
  const std::vector<CacheEntry> copies = entries;
  CacheSampleSource source(device(), std::move(entries));
  const int va = copies[0].num_vertices;
  REQUIRE(source.size() == static_cast<std::size_t>(va + copies[1].num_vertices));
  CHECK(source.sample_shape() == Shape{1, copies[0].num_channels(), 8, 8});

  // Samples from both meshes, out of order, one repeated.
  const std::vector<std::size_t> ids = {static_cast<std::size_t>(va + 5), 3, 0, static_cast<std::size_t>(va), 3};
  Tensor inputs;
  std::vector<int> labels;
  source.batch(device(), ids, inputs, labels);
  REQUIRE(inputs.shape() == Shape{5, copies[0].num_channels(), 8, 8});
  const std::vector<float> got = inputs.download();
  const std::size_t per = source.sample_shape().sample_size();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::size_t mesh = source.mesh_of(ids[i]);
    const int vertex = source.vertex_of(ids[i]);
    CHECK(mesh == (ids[i] >= static_cast<std::size_t>(va) ? 1u : 0u));
    const CacheEntry& e = copies[mesh];
    const std::vector<float> want = reference_raster(e.grids, e.descriptors, e.num_channels());
    const std::vector<float> expected(want.begin() + static_cast<std::ptrdiff_t>(vertex * per),
                                      want.begin() + static_cast<std::ptrdiff_t>((vertex + 1) * per));
    const std::vector<float> sample(got.begin() + static_cast<std::ptrdiff_t>(i * per),
                                    got.begin() + static_cast<std::ptrdiff_t>((i + 1) * per));
    check_close("sample " + std::to_string(ids[i]), sample, expected, Tolerance{1e-6, 1e-6});
    CHECK(labels[i] == e.vertex_labels[vertex] - 1);
    CHECK(source.label(ids[i]) == labels[i]);
  }
  CHECK_THROWS_AS(source.batch(device(), {source.size()}, inputs, labels), patchseg::Error);
}

TEST_CASE("the validation split is stable and by name", "[pipeline][cache]") {
  std::vector<CacheEntry> entries(200);
  for (int i = 0; i < 200; ++i) entries[i].name = "mesh_" + std::to_string(i);
  std::vector<CacheEntry> validation;
  split_validation(entries, 0.1, 0.0, validation);
  CHECK(entries.size() + validation.size() == 200);
  CHECK(validation.size() > 5);
  CHECK(validation.size() < 40);
  // The same names go to validation when the list is reordered.
  std::vector<CacheEntry> reversed(200);
  for (int i = 0; i < 200; ++i) reversed[i].name = "mesh_" + std::to_string(199 - i);
  std::vector<CacheEntry> validation2;
  split_validation(reversed, 0.1, 0.0, validation2);
  REQUIRE(validation2.size() == validation.size());
  std::vector<std::string> a, b;
  for (const auto& e : validation) a.push_back(e.name);
  for (const auto& e : validation2) b.push_back(e.name);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  CHECK(a == b);
  CHECK_THROWS_AS(split_validation(entries, 1.0, 0.0, validation), patchseg::Error);
  CHECK_THROWS_AS(split_validation(entries, 0.5, 0.6, validation), patchseg::Error);
}

TEST_CASE("validation offsets k/5 split the meshes into five disjoint folds", "[pipeline][cache]") {
  std::vector<std::string> all;
  for (int i = 0; i < 200; ++i) all.push_back("mesh_" + std::to_string(i));
  std::vector<std::string> seen;
  for (int fold = 0; fold < 5; ++fold) {
    std::vector<CacheEntry> entries(all.size());
    for (std::size_t i = 0; i < all.size(); ++i) entries[i].name = all[i];
    std::vector<CacheEntry> validation;
    split_validation(entries, 0.2, fold * 0.2, validation);
    CHECK(entries.size() + validation.size() == all.size());
    CHECK(validation.size() > 20);
    for (const auto& e : validation) seen.push_back(e.name);
  }
  std::sort(seen.begin(), seen.end());
  std::sort(all.begin(), all.end());
  CHECK(seen == all);  // every mesh in exactly one fold
  // The default split (a tenth from offset 0) lies inside fold 0 of five, so
  // out-of-fold predictions of the usual validation meshes come from one model.
  std::vector<CacheEntry> tenth(all.size()), fifth(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) tenth[i].name = fifth[i].name = all[i];
  std::vector<CacheEntry> in_tenth, in_fifth;
  split_validation(tenth, 0.1, 0.0, in_tenth);
  split_validation(fifth, 0.2, 0.0, in_fifth);
  std::set<std::string> fold0;
  for (const auto& e : in_fifth) fold0.insert(e.name);
  for (const auto& e : in_tenth) CHECK(fold0.count(e.name) == 1);
}
