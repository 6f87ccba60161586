#pragma once
// ResNet50 (He et al. 2016, bottleneck blocks 3-4-6-3) for the 32 x 32 patch
// grids, the stem and downsampling of residual networks for small images:
//
//   stem   conv1 3 x 3 stride 1, C -> 64, batch norm + ReLU (no 7 x 7 stride-2
//          convolution, no max-pool: on 32 x 32 grids they would leave 8 x 8
//          before the first block)
//   stages 1..4 of 3, 4, 6, 3 bottleneck blocks, widths 64, 128, 256, 512:
//          1 x 1 C -> m, bn + ReLU; 3 x 3 m -> m (stride s), bn + ReLU;
//          1 x 1 m -> 4m, bn; plus the shortcut (identity, or a 1 x 1 stride-s
//          projection and bn where the shape changes: the first block of
//          each stage); ReLU after the sum. s = 2 in the first block of
//          stages 2..4 (on the 3 x 3, as torchvision's ResNet v1.5), so the
//          grids go 32 -> 32 -> 16 -> 8 -> 4
//   pool   global average pooling: 4m = 2048 features
//   head   VGG16's: fc6 2048 -> H, ReLU, dropout; fc7 H -> H, ReLU, dropout;
//          fc8 H -> classes (H = 512 * width by default)
//
// Every width is max(8, round(base * width)) (NetworkOptions), the 4m outputs
// included. The convolutions carry a bias like VGG16's (redundant before a
// batch norm, which removes it; kept so every convolution is one layer kind
// and checkpoint names follow one rule). Odd grid sizes work: a stride-2
// layer gives ceil(H / 2) on both paths.
//
// The 3 x 3 stride-1 convolutions are Conv3x3 (its direct and Winograd
// algorithms; in inference fused with the batch norm and ReLU after them), the
// 1 x 1 and stride-2 3 x 3 ones Conv2d (im2col + GEMM), the sums ResidualAdd.
//
// Layers: conv1, bn1 (stem); layer<s>_<b>_conv1..3, _bn1..3, and where the
// block projects, layer<s>_<b>_shortcut, _shortcut_bn (s 1..4, b 0-based);
// pool; fc6, relu6, drop6, fc7, relu7, drop7, fc8. Tensors are named as
// VGG16's ("<layer>.weight", "<layer>.running_mean", ...).

#include <memory>
#include <vector>

#include "nn/layers/conv2d.hpp"
#include "nn/layers/residual_add.hpp"
#include "nn/models/network.hpp"

namespace patchseg::nn {

// The widths of `options`: the stem, then each stage's bottleneck width m and
// output width 4m (9 values; 64, 64, 256, 128, 512, 256, 1024, 512, 2048 at 1).
std::vector<int> resnet50_channels(const NetworkOptions& options);

class ResNet50 final : public Network {
 public:
  // Throws patchseg::Error on invalid options or another architecture's.
  ResNet50(cl::DeviceContext& context, NetworkOptions options);

  const Tensor& forward(const Tensor& input) override;

 private:
  struct Bottleneck {
    // Its layers' indices in layers(): first_layer ..< end_layer, in the
    // order conv1, bn1 (the 1 x 1 reduce), conv2, bn2 (the 3 x 3, stride 1:
    // Conv3x3, or 2: Conv2d), conv3, bn3 (the 1 x 1 expand), and where it
    // projects, the shortcut and its bn.
    std::size_t first_layer;
    std::size_t end_layer;
    bool projects = false;                    // else the shortcut is the identity
    std::unique_ptr<ResidualAdd> join;        // ReLU(main + shortcut)
    std::unique_ptr<ResidualAdd> input_grad;  // d main + d shortcut
  };

  // bn(conv(x)) in the current mode of the convolution layers()[conv_layer]
  // and the batch norm after it, a 3 x 3 stride-1 conv and a batch norm with
  // ReLU fused in evaluation mode.
  const Tensor& conv_bn(std::size_t conv_layer, const Tensor& x);
  const Tensor& block_forward(Bottleneck& block, const Tensor& x);
  const Tensor& block_backward(Bottleneck& block, const Tensor& output_grad);
  // The shortcut's gradient is taken after the main path's, so a block
  // reports its layers done (last to first) once all of them are.
  void run_backward(const Tensor& logits_grad, const LayerDone& on_layer_done) override;

  std::vector<Bottleneck> blocks_;
  std::size_t head_begin_ = 0;  // index of fc6 in layers()
  bool have_forward_ = false;
};

}  // namespace patchseg::nn
