#include "nn/models/network.hpp"

#include <map>
#include <utility>

#include "nn/layers/conv3x3.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

NetworkOptions small_network(Architecture architecture) {
  NetworkOptions o;
  o.architecture = architecture;
  o.width = 0.125;
  o.input_channels = 3;
  o.input_size = 8;
  o.pools = 3;
  return o;
}

// Passes per (layer, pass) a timer saw.
using PassCounts = std::map<std::pair<std::size_t, Network::Pass>, int>;

Network::LayerTimer counting_timer(PassCounts& counts) {
  return [&counts](std::size_t layer, Network::Pass pass, double seconds) {
    CHECK(seconds >= 0.0);
    ++counts[{layer, pass}];
  };
}

}  // namespace

TEST_CASE("a layer timer sees every layer pass and leaves the results unchanged", "[nn][network][profiling]") {
  for (const Architecture architecture : {Architecture::kVgg16, Architecture::kResNet50}) {
    INFO(architecture_name(architecture));
    const NetworkOptions o = small_network(architecture);
    const std::unique_ptr<Network> plain = make_network(device(), o), timed = make_network(device(), o);
    PassCounts counts;
    timed->set_layer_timer(counting_timer(counts));
    const Tensor x = make_tensor(plain->input_shape(2), random_values(plain->input_shape(2).count(), -1, 1, 31));
    const Tensor g = make_tensor({2, o.classes, 1, 1}, random_values(2 * o.classes, -1, 1, 32));
    CHECK(plain->forward(x).download() == timed->forward(x).download());
    plain->backward(g);
    timed->backward(g);
    const auto plain_parameters = plain->parameters(), timed_parameters = timed->parameters();
    for (std::size_t i = 0; i < plain_parameters.size(); ++i)
      CHECK(plain_parameters[i]->grad.download() == timed_parameters[i]->grad.download());

    // Training: one forward and one backward per layer; ResNet50 adds each
    // block's residual sum (forward and backward, under bn3) and the sum of
    // its input gradients (under conv1).
    const std::size_t layers = plain->layers().size();
    std::size_t blocks = 0, forwards = 0, backwards = 0;
    for (std::size_t l = 0; l < layers; ++l) {
      const std::string& name = plain->layers()[l].name;
      if (name.size() > 6 && name.substr(name.size() - 6) == "_conv1") ++blocks;
      CHECK(counts[{l, Network::Pass::kForward}] >= 1);
      CHECK(counts[{l, Network::Pass::kBackward}] >= 1);
      forwards += counts[{l, Network::Pass::kForward}];
      backwards += counts[{l, Network::Pass::kBackward}];
    }
    CHECK(forwards == layers + blocks);
    CHECK(backwards == layers + 2 * blocks);

    // Inference: a 3 x 3 convolution with its batch norm and ReLU is one
    // pass, under the convolution.
    counts.clear();
    plain->set_mode(Mode::kEval);
    timed->set_mode(Mode::kEval);
    CHECK(plain->forward(x).download() == timed->forward(x).download());
    for (std::size_t l = 0; l + 1 < layers; ++l) {
      if (dynamic_cast<Conv3x3*>(plain->layers()[l].layer) == nullptr) continue;
      CHECK(counts[{l, Network::Pass::kForward}] == 1);
      CHECK(counts[{l + 1, Network::Pass::kForward}] == 0);
    }
  }
}
