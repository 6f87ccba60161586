// VGG16 structure: every layer's output shape for widths 1 and 0.25 with and
// without batch normalization (from an actual forward pass on the device),
// the parameter count from the layer formulas, option validation and
// deterministic inference.

#include <cmath>
#include <string>

#include "host/core/error.hpp"
#include "nn/layers/batch_norm2d.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/layers/dropout.hpp"
#include "nn/layers/linear.hpp"
#include "nn/models/vgg16.hpp"
#include "tests/nn/nn_test_support.hpp"
#include "tests/nn/training_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

struct ExpectedLayer {
  std::string name;
  Shape output;
};

// The layer list and output shapes VGG16-D must have, built from the
// configuration table (independently of the model's code).
std::vector<ExpectedLayer> expected_layers(const Vgg16Options& o, int batch) {
  const int convs[5] = {2, 2, 3, 3, 3};
  const int base[5] = {64, 128, 256, 512, 512};
  auto scale = [&](int b) { return std::max(8, static_cast<int>(std::lround(b * o.width))); };
  std::vector<ExpectedLayer> e;
  int side = o.input_size, c = 0;
  for (int b = 0; b < 5; ++b) {
    c = scale(base[b]);
    for (int i = 1; i <= convs[b]; ++i) {
      const std::string s = std::to_string(b + 1) + "_" + std::to_string(i);
      e.push_back({"conv" + s, {batch, c, side, side}});
      e.push_back({(o.batch_norm ? "bn" : "relu") + s, {batch, c, side, side}});
    }
    if (b < o.pools) {
      side /= 2;
      e.push_back({"pool" + std::to_string(b + 1), {batch, c, side, side}});
    }
  }
  const int hidden = scale(512);
  for (const char* n : {"6", "7"}) {
    e.push_back({std::string("fc") + n, {batch, hidden, 1, 1}});
    e.push_back({std::string("relu") + n, {batch, hidden, 1, 1}});
    if (o.dropout > 0) e.push_back({std::string("drop") + n, {batch, hidden, 1, 1}});
  }
  e.push_back({"fc8", {batch, o.classes, 1, 1}});
  return e;
}

// Weights and biases of every convolution and linear layer plus gamma and
// beta of every batch normalization, from the configuration table.
std::size_t expected_parameter_count(const Vgg16Options& o) {
  const int convs[5] = {2, 2, 3, 3, 3};
  const int base[5] = {64, 128, 256, 512, 512};
  auto scale = [&](int b) { return std::max(8, static_cast<int>(std::lround(b * o.width))); };
  std::size_t count = 0;
  int in = o.input_channels;
  for (int b = 0; b < 5; ++b) {
    const int c = scale(base[b]);
    for (int i = 0; i < convs[b]; ++i) {
      count += static_cast<std::size_t>(c) * in * 9 + c + (o.batch_norm ? 2 * c : 0);
      in = c;
    }
  }
  const int side = o.input_size >> o.pools;
  const std::size_t features = static_cast<std::size_t>(in) * side * side;
  const std::size_t hidden = scale(512);
  count += hidden * features + hidden + hidden * hidden + hidden + o.classes * hidden + o.classes;
  return count;
}

void check_layer_shapes(const Vgg16Options& options, int batch) {
  INFO(describe(options) << " batch " << batch);
  Vgg16 model(device(), options);
  const auto expected = expected_layers(options, batch);
  REQUIRE(model.layers().size() == expected.size());
  const Shape in = model.input_shape(batch);
  const Tensor x = make_tensor(in, random_values(in.count(), -1, 1, 5));
  model.set_mode(Mode::kEval);
  const Tensor& logits = model.forward(x);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    INFO("layer " << i << " " << expected[i].name);
    CHECK(model.layers()[i].name == expected[i].name);
    REQUIRE(model.layer_output(i) != nullptr);
    CHECK(model.layer_output(i)->shape().str() == expected[i].output.str());
  }
  CHECK(logits.shape() == Shape{batch, options.classes, 1, 1});
  CHECK(model.parameter_count() == expected_parameter_count(options));
  for (const float v : logits.download()) CHECK(std::isfinite(v));
}

}  // namespace

TEST_CASE("vgg16 layer shapes at width 1 and 0.25, with and without batch norm", "[nn][vgg16]") {
  for (const double width : {1.0, 0.25}) {
    for (const bool bn : {true, false}) {
      Vgg16Options o;  // 31 x 32 x 32 inputs, 8 classes
      o.width = width;
      o.batch_norm = bn;
      check_layer_shapes(o, width == 1.0 ? 1 : 3);
    }
  }
}

TEST_CASE("vgg16 at width 1 is configuration D with a 512-wide head", "[nn][vgg16]") {
  const Vgg16Options o;
  CHECK(vgg16_conv_channels(o) == std::vector<int>{64, 64, 128, 128, 256, 256, 256, 512, 512, 512, 512, 512, 512});
  CHECK(head_hidden_width(o) == 512);
  Vgg16Options quarter;
  quarter.width = 0.25;
  CHECK(vgg16_conv_channels(quarter) == std::vector<int>{16, 16, 32, 32, 64, 64, 64, 128, 128, 128, 128, 128, 128});
  // Channels never drop below 8.
  Vgg16Options tiny;
  tiny.width = 0.01;
  for (const int c : vgg16_conv_channels(tiny)) CHECK(c == 8);
  CHECK(head_hidden_width(tiny) == 8);
}

TEST_CASE("vgg16 with fewer pools takes grids not divisible by 32", "[nn][vgg16]") {
  Vgg16Options o = tiny_vgg16(4);
  o.input_size = 24;
  CHECK_THROWS_AS(Vgg16(device(), o), patchseg::Error);
  o.pools = 3;  // 24 -> 3 x 3 x 64 features into fc6
  check_layer_shapes(o, 2);
  o.dropout = 0.0f;  // no dropout layers
  check_layer_shapes(o, 1);
}

TEST_CASE("vgg16 rejects invalid options and inputs", "[nn][vgg16]") {
  Vgg16Options o = tiny_vgg16();
  o.width = 0;
  CHECK_THROWS_AS(Vgg16(device(), o), patchseg::Error);
  o = tiny_vgg16();
  o.pools = 6;
  CHECK_THROWS_AS(Vgg16(device(), o), patchseg::Error);
  o = tiny_vgg16();
  o.dropout = 1.0f;
  CHECK_THROWS_AS(Vgg16(device(), o), patchseg::Error);
  Vgg16 model(device(), tiny_vgg16(8));
  const Tensor wrong = make_tensor({2, 7, 32, 32}, std::vector<float>(2 * 7 * 32 * 32, 0.0f));
  CHECK_THROWS_WITH(model.forward(wrong), Catch::Contains("expects N x 8x32x32"));
  const Tensor grad = make_tensor({1, 8, 1, 1}, std::vector<float>(8, 0.0f));
  CHECK_THROWS_WITH(model.backward(grad), Catch::Contains("before forward"));
}

TEST_CASE("vgg16 initialization and inference are deterministic", "[nn][vgg16]") {
  const Vgg16Options o = tiny_vgg16(8);
  Vgg16 a(device(), o), b(device(), o);
  Vgg16Options other_seed = o;
  other_seed.seed = o.seed + 1;
  Vgg16 c(device(), other_seed);
  const auto pa = a.named_parameters(), pb = b.named_parameters(), pc = c.named_parameters();
  REQUIRE(pa.size() == pb.size());
  bool any_differs = false;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    CHECK(pa[i].first == pb[i].first);
    CHECK(pa[i].second->value.download() == pb[i].second->value.download());
    any_differs |= pa[i].second->value.download() != pc[i].second->value.download();
  }
  CHECK(any_differs);
  const Shape in = a.input_shape(4);
  const Tensor x = make_tensor(in, random_values(in.count(), -1, 1, 9));
  a.set_mode(Mode::kEval);
  const std::vector<float> first = a.forward(x).download();
  const std::vector<float> second = a.forward(x).download();
  CHECK(first == second);
}

TEST_CASE("vgg16 inference with fused conv, batch norm and ReLU equals the layer-by-layer pass", "[nn][vgg16]") {
  for (const bool batch_norm : {true, false}) {
    Vgg16 model(device(), tiny_vgg16(8, batch_norm));
    std::uint64_t seed = 40;
    for (const Vgg16::NamedLayer& l : model.layers()) {  // running statistics far from 0 and 1
      if (auto* bn = dynamic_cast<BatchNorm2d*>(l.layer)) {
        bn->gamma().value.upload(random_values(bn->channels(), 0.5f, 1.5f, ++seed));
        bn->beta().value.upload(random_values(bn->channels(), -0.5f, 0.5f, ++seed));
        bn->running_mean().upload(random_values(bn->channels(), -0.3f, 0.3f, ++seed));
        bn->running_var().upload(random_values(bn->channels(), 0.5f, 2.0f, ++seed));
      }
    }
    const Shape in = model.input_shape(3);
    const Tensor x = make_tensor(in, random_values(in.count(), -1, 1, 11));
    model.set_mode(Mode::kEval);
    const std::vector<float> fused = model.forward(x).download();
    const Tensor* y = &x;
    for (const Vgg16::NamedLayer& l : model.layers()) y = &l.layer->forward(*y, Mode::kEval);
    const std::vector<float> separate = y->download();
    REQUIRE(fused.size() == separate.size());
    double scale = 0.0;
    for (const float v : separate) scale = std::max(scale, std::abs(static_cast<double>(v)));
    INFO("batch norm " << batch_norm << ", largest logit " << scale);
    REQUIRE(scale > 1e-3);
    for (std::size_t i = 0; i < fused.size(); ++i) CHECK(std::abs(fused[i] - separate[i]) <= 1e-5 * scale);
  }
}
