#include "nn/models/resnet50.hpp"

#include "nn/models/vgg16.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

NetworkOptions resnet50_options(double width, int input_channels = 31) {
  NetworkOptions o;
  o.architecture = Architecture::kResNet50;
  o.width = width;
  o.input_channels = input_channels;
  return o;
}

// The parameters of ResNet50 as nn/models/resnet50.hpp describes it, counted
// from the layer formulas: a k x k convolution C -> K has K*C*k*k + K, a batch
// norm 2C, a linear layer F -> O has O*F + O.
std::size_t counted_parameters(const NetworkOptions& o) {
  const auto conv = [](std::size_t c, std::size_t k, std::size_t size) { return k * c * size * size + k; };
  const auto bn = [](std::size_t c) { return 2 * c; };
  const std::vector<int> w = resnet50_channels(o);
  const int blocks[4] = {3, 4, 6, 3};
  std::size_t count = conv(o.input_channels, w[0], 3) + bn(w[0]);
  std::size_t in = w[0];
  for (int s = 0; s < 4; ++s) {
    const std::size_t mid = w[1 + 2 * s], out = w[2 + 2 * s];
    for (int b = 0; b < blocks[s]; ++b) {
      count += conv(in, mid, 1) + bn(mid) + conv(mid, mid, 3) + bn(mid) + conv(mid, out, 1) + bn(out);
      if (b == 0) count += conv(in, out, 1) + bn(out);  // every stage's first block projects
      in = out;
    }
  }
  const std::size_t hidden = head_hidden_width(o);
  return count + hidden * in + hidden + hidden * hidden + hidden + o.classes * hidden + o.classes;
}

}  // namespace

TEST_CASE("resnet50 widths follow the multiplier with bottlenecks of expansion 4", "[nn][resnet50]") {
  CHECK(resnet50_channels(resnet50_options(1.0)) == std::vector<int>{64, 64, 256, 128, 512, 256, 1024, 512, 2048});
  CHECK(resnet50_channels(resnet50_options(0.25)) == std::vector<int>{16, 16, 64, 32, 128, 64, 256, 128, 512});
  // The floor of 8 channels applies to every layer, the 4m outputs too.
  CHECK(resnet50_channels(resnet50_options(0.03)) == std::vector<int>{8, 8, 8, 8, 15, 8, 31, 15, 61});
  CHECK(head_hidden_width(resnet50_options(0.25)) == 128);
  CHECK(layer_widths(resnet50_options(0.5)) == resnet50_channels(resnet50_options(0.5)));
}

TEST_CASE("resnet50 layers, parameters and output shape", "[nn][resnet50]") {
  const NetworkOptions o = resnet50_options(0.125, 7);
  ResNet50 model(device(), o);
  CHECK(model.parameter_count() == counted_parameters(o));
  std::size_t shortcuts = 0, strided = 0;
  for (const Network::NamedLayer& l : model.layers()) {
    if (l.name.size() > 9 && l.name.substr(l.name.size() - 9) == "_shortcut") ++shortcuts;
    if (auto* conv = dynamic_cast<Conv2d*>(l.layer); conv != nullptr && conv->geometry().stride == 2) ++strided;
  }
  CHECK(shortcuts == 4);
  CHECK(strided == 6);  // the 3 x 3 and the projection of stages 2..4
  CHECK(model.layers().front().name == "conv1");
  CHECK(model.layers().back().name == "fc8");
  const Tensor x = make_tensor(model.input_shape(2), random_values(model.input_shape(2).count(), -1, 1, 4));
  for (const Mode mode : {Mode::kTrain, Mode::kEval}) {
    model.set_mode(mode);
    const Tensor& y = model.forward(x);
    CHECK(y.shape() == Shape{2, 8, 1, 1});
    for (const float v : y.download()) CHECK(std::isfinite(v));
  }
  CHECK(model.training_steps() == 1);
}

TEST_CASE("make_network builds the architecture the options name and each network refuses the other one's options",
          "[nn][resnet50]") {
  NetworkOptions o = resnet50_options(0.125, 3);
  o.input_size = 8;
  const std::unique_ptr<Network> resnet = make_network(device(), o);
  CHECK(dynamic_cast<ResNet50*>(resnet.get()) != nullptr);
  CHECK(describe(resnet->options()) == "resnet50 width 0.125 input 3x8x8 head 64 classes 8");
  CHECK_THROWS_AS(Vgg16(device(), o), patchseg::Error);
  o.architecture = Architecture::kVgg16;
  o.pools = 3;
  CHECK(dynamic_cast<Vgg16*>(make_network(device(), o).get()) != nullptr);
  CHECK_THROWS_AS(ResNet50(device(), o), patchseg::Error);
  CHECK(parse_architecture("resnet50") == Architecture::kResNet50);
  CHECK_THROWS_WITH(parse_architecture("resnet18"), Catch::Contains("expected vgg16 or resnet50"));
}

TEST_CASE("resnet50 rejects invalid options and inputs", "[nn][resnet50]") {
  NetworkOptions o = resnet50_options(0.125, 3);
  o.batch_norm = false;
  CHECK_THROWS_WITH(ResNet50(device(), o), Catch::Contains("needs its batch normalization"));
  o = resnet50_options(0.0, 3);
  CHECK_THROWS_AS(ResNet50(device(), o), patchseg::Error);
  o = resnet50_options(0.125, 3);
  o.input_size = 8;
  ResNet50 model(device(), o);
  const Tensor wrong = make_tensor({1, 4, 8, 8}, std::vector<float>(256, 0.0f));
  CHECK_THROWS_WITH(model.forward(wrong), Catch::Contains("ResNet50: input is 1x4x8x8"));
  CHECK_THROWS_WITH(model.backward(wrong), Catch::Contains("backward before forward"));
}
