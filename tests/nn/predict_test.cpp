// Inference: probabilities are the softmax of the evaluation-mode logits,
// rows sum to 1, chunking does not change them, and evaluate() counts
// correct predictions; mirror averaging is the mean over a grid and its
// mirror image.

#include <cmath>
#include <numeric>

#include "host/raster/reference_raster.hpp"
#include "nn/predict.hpp"
#include "tests/nn/nn_test_support.hpp"
#include "tests/nn/training_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

TEST_CASE("softmax_rows and argmax_rows on known values", "[nn][predict]") {
  const std::vector<float> z = {0.0f, std::log(3.0f), 1000.0f, 1000.0f};
  const std::vector<float> p = softmax_rows(z, 2);
  CHECK(p[0] == Approx(0.25));
  CHECK(p[1] == Approx(0.75));
  CHECK(p[2] == Approx(0.5));                          // no overflow
  CHECK(argmax_rows(z, 2) == std::vector<int>{1, 0});  // first of a tie
}

TEST_CASE("predict gives chunk-independent softmax probabilities", "[nn][predict]") {
  Vgg16 model(device(), tiny_vgg16(8));
  const int n = 7;  // a prime: chunks of 3 leave a remainder
  const Shape in = model.input_shape(n);
  const std::vector<float> inputs = random_values(in.count(), -1, 1, 41);
  const std::vector<float> whole = predict(model, inputs, 256);
  const std::vector<float> chunked = predict(model, inputs, 3);
  REQUIRE(whole.size() == static_cast<std::size_t>(n * 8));
  CHECK(model.mode() == Mode::kTrain);  // restored
  for (int r = 0; r < n; ++r) {
    double sum = 0.0;
    for (int k = 0; k < 8; ++k) sum += whole[r * 8 + k];
    CHECK(sum == Approx(1.0).epsilon(1e-6));
  }
  check_close("chunked vs whole", chunked, whole, tolerances::kDeviceFloat);
  model.set_mode(Mode::kEval);
  const Tensor x = make_tensor(in, inputs);
  const std::vector<float> direct = softmax_rows(model.forward(x).download(), 8);
  check_close("predict vs forward", whole, direct, tolerances::kDeviceFloat);
}

TEST_CASE("mirror averaging is the mean of the grids' and their mirrors' probabilities", "[nn][predict]") {
  Vgg16 model(device(), tiny_vgg16(8));
  const int n = 5;
  const Shape in = model.input_shape(n);
  const std::vector<float> inputs = random_values(in.count(), -1, 1, 43);
  std::vector<float> mirrored = inputs;
  patchseg::mirror_raster_rows(mirrored, in.c, in.h, std::vector<std::int32_t>(n, 1));
  const std::vector<float> plain = predict(model, inputs, 2);
  const std::vector<float> of_mirrors = predict(model, mirrored, 2);
  const std::vector<float> averaged = predict(model, inputs, 2, TestTimeMirror::kAverage);
  std::vector<float> mean(plain.size());
  for (std::size_t k = 0; k < mean.size(); ++k) mean[k] = 0.5f * (plain[k] + of_mirrors[k]);
  check_close("averaged vs mean", averaged, mean, tolerances::kDeviceFloat);
  CHECK(averaged != plain);  // the network is not symmetric by itself
  CHECK(parse_test_time_mirror(to_string(TestTimeMirror::kAverage)) == TestTimeMirror::kAverage);
  CHECK_THROWS_WITH(parse_test_time_mirror("both"), Catch::Contains("expected off or average"));
}

TEST_CASE("evaluate scores predictions against labels", "[nn][predict]") {
  Vgg16 model(device(), tiny_vgg16(8));
  MemorySampleSource data = pattern_dataset(8, 2, 8, 32, 5);
  std::vector<std::size_t> ids(data.size());
  std::iota(ids.begin(), ids.end(), std::size_t{0});
  const std::vector<float> p = predict(model, data, ids, 5);
  const Evaluation e = evaluate(model, data, {}, 5);
  CHECK(e.samples == data.size());
  std::size_t correct = 0;
  double loss = 0.0;
  const std::vector<int> best = argmax_rows(p, 8);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    correct += best[i] == data.label(i);
    loss -= std::log(static_cast<double>(p[i * 8 + data.label(i)]));
  }
  CHECK(e.predicted == best);
  CHECK(e.accuracy == Approx(static_cast<double>(correct) / ids.size()));
  CHECK(e.loss == Approx(loss / ids.size()).epsilon(1e-5));
}
