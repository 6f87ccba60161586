#include "nn/gradient_buckets.hpp"

#include <catch2/catch.hpp>

#include "tests/nn/mirrored_ranks.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

Parameter gradient_parameter(int count, std::uint64_t seed) {
  const Shape shape{count, 1, 1, 1};
  return {"p", make_tensor(shape, random_values(shape.count(), -1, 1, seed)),
          make_tensor(shape, random_values(shape.count(), -1, 1, seed + 1))};
}

}  // namespace

TEST_CASE("gradient buckets: fixed buckets from the last layer, started as their layers finish, summed in place",
          "[nn][data_parallel]") {
  // Layers 0..3: 300 + 10 values, none, 1000 + 5, 50; buckets of 1024 floats.
  Parameter w0 = gradient_parameter(300, 1), b0 = gradient_parameter(10, 3), w2 = gradient_parameter(1000, 5),
            b2 = gradient_parameter(5, 7), w3 = gradient_parameter(50, 9);
  const std::vector<Parameter*> all = {&w0, &b0, &w2, &b2, &w3};
  std::vector<std::vector<float>> before;
  for (Parameter* p : all) before.push_back(p->grad.download());
  MirroredRanks ranks;
  GradientBuckets buckets(ranks, {{&w0, &b0}, {}, {&w2, &b2}, {&w3}}, 1024 * sizeof(float));
  // Backward order: w3, w2 (the first bucket reaches 1050 values), then b2, w0, b0.
  CHECK(buckets.bucket_count() == 2);
  CHECK(buckets.values() == 1365);
  for (int step = 0; step < 2; ++step) {
    ranks.started.clear();
    buckets.layer_done(3);
    CHECK(ranks.started.empty());
    buckets.layer_done(2);
    CHECK(ranks.started == std::vector<std::size_t>{1050});
    buckets.layer_done(1);
    CHECK(ranks.started.size() == 1);
    buckets.layer_done(0);
    CHECK(ranks.started == std::vector<std::size_t>{1050, 315});
    buckets.finish();
    const float factor = step == 0 ? 2.0f : 4.0f;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const std::vector<float> after = all[i]->grad.download();
      for (std::size_t j = 0; j < after.size(); ++j) REQUIRE(after[j] == factor * before[i][j]);
    }
  }
  CHECK(ranks.progress_calls == 8);
  // finish() alone starts whatever layer_done did not.
  ranks.started.clear();
  buckets.finish();
  CHECK(ranks.started == std::vector<std::size_t>{1050, 315});
}
