#pragma once
// VGG16, configuration D of Simonyan and Zisserman (2015), on the patch grids:
// thirteen 3 x 3 convolutions (padding 1, stride 1), each followed by an
// optional batch normalization and a ReLU, in five blocks of
//   64, 64 | 128, 128 | 256, 256, 256 | 512, 512, 512 | 512, 512, 512
// channels (times the width multiplier), each block ending in a 2 x 2 max-pool,
// then a classifier head of three fully connected layers:
//   fc6 F -> H, ReLU, dropout;  fc7 H -> H, ReLU, dropout;  fc8 H -> classes
// where F = (last block's channels) * S * S with S = R / 2^pools the final
// feature map side, and H the hidden width (512 * width by default: VGG's
// 4096-wide head was sized for a 7 x 7 x 512 feature map; on 32 x 32 grids
// the five pools leave 1 x 1 x 512, and a head as wide as that feature keeps
// the head at ~3.5% of the parameters; a 4096-wide head would add 19M
// parameters to a 14.7M-parameter feature extractor for 512 inputs).
//
// A Network (nn/models/network.hpp): input N x C x R x R grids (C = 31
// descriptor channels, R = 32 by default), output N x classes logits.
// Weights are He-normal from the seed (one derived seed per layer), biases 0; results are deterministic on a device.
//
// Layers are named as in VGG: conv<b>_<i>, bn<b>_<i> (the batch norm and the
// ReLU after it in one layer) or, without batch norm, relu<b>_<i>, pool<b>,
// fc6, relu6, drop6, fc7, relu7, drop7, fc8. Parameters are
// "<layer>.weight", "<layer>.bias", "<layer>.gamma", "<layer>.beta"; the
// batch-norm running statistics are "<layer>.running_mean" / ".running_var".

#include <cstdint>
#include <string>
#include <vector>

#include "nn/models/network.hpp"

namespace patchseg::nn {

// VGG16 reads the common options; pools is its alone.
using Vgg16Options = NetworkOptions;

// The thirteen convolution widths of `options` (after the multiplier).
std::vector<int> vgg16_conv_channels(const NetworkOptions& options);

class Vgg16 final : public Network {
 public:
  // Throws patchseg::Error on invalid options or another architecture's.
  Vgg16(cl::DeviceContext& context, NetworkOptions options = {});

  const Tensor& forward(const Tensor& input) override;

  // The output of layer i of the last forward pass (nullptr before one).
  const Tensor* layer_output(std::size_t i) const { return outputs_.at(i); }

 private:
  void run_backward(const Tensor& logits_grad, const LayerDone& on_layer_done) override;

  std::vector<const Tensor*> outputs_;
};

}  // namespace patchseg::nn
