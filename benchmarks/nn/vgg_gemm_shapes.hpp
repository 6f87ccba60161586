#pragma once
// The GEMMs of one training step of the project's VGG16 (configuration D) on
// 31-channel 32x32 grids, as convolution by im2col + GEMM over the whole
// mini-batch. All matrices are row-major; activations are channel-major
// (C x B*H*W), so the 1x1 maps after the last pooling feed the classifier as
// a C x B matrix and the classifier's fully connected layers are the same
// GEMMs as a 1x1 convolution.
//
// A conv layer with Cin input and Cout output channels on H x W maps, batch B,
// P = B*H*W columns and Kc = Cin*9 (3x3 kernel, pad 1):
//   forward       Y[Cout x P]  = W[Cout x Kc] * col[Kc x P]        M=Cout N=P  K=Kc  (N, N)
//   weight grad   dW[Cout x Kc] = dY[Cout x P] * col^T               M=Cout N=Kc K=P   (N, T)
//   input grad    dcol[Kc x P] = W^T * dY[Cout x P]                  M=Kc   N=P  K=Cout (T, N)
// (conv1_1 has no input gradient: its input is data). A fully connected layer
// In -> Out on X[In x B]: forward M=Out N=B K=In (N, N); weight grad M=Out
// N=In K=B (N, T); input grad M=In N=B K=Out (T, N).
//
// Width multiplier w scales every conv width (64, 128, 256, 512) and the
// classifier's hidden width (512): channels = max(1, round(w * c)). The input
// has 31 channels and the classifier ends in 8 classes whatever w.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace patchseg::bench {

enum class GemmPass { kForward, kWeightGrad, kInputGrad };

inline const char* pass_name(GemmPass pass) {
  switch (pass) {
    case GemmPass::kForward:
      return "forward";
    case GemmPass::kWeightGrad:
      return "weight_grad";
    case GemmPass::kInputGrad:
      return "input_grad";
  }
  return "";
}

struct LayerGemm {
  std::string layer;  // "conv3_2", "fc1"
  GemmPass pass = GemmPass::kForward;
  std::size_t m = 0, n = 0, k = 0;
  bool trans_a = false;  // A is stored transposed (k x m)
  bool trans_b = false;  // B is stored transposed (n x k)
  double flops() const { return 2.0 * double(m) * double(n) * double(k); }
};

struct VggGemmOptions {
  double width = 1.0;      // width multiplier w (1, 0.5, 0.25)
  std::size_t batch = 64;  // mini-batch size B
  std::size_t input_channels = 31;
  std::size_t grid = 32;  // input grid side (32 x 32)
  std::size_t classes = 8;
  std::size_t fc_hidden = 512;  // hidden width of the two hidden FC layers before w
};

inline std::vector<LayerGemm> vgg_gemm_shapes(const VggGemmOptions& o = {}) {
  auto scaled = [&](std::size_t c) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(o.width * double(c))));
  };
  struct Conv {
    const char* name;
    std::size_t out;  // unscaled output width
  };
  // Blocks of configuration D; each block ends in a 2x2 max pooling.
  const std::vector<std::vector<Conv>> blocks = {{{"conv1_1", 64}, {"conv1_2", 64}},
                                                 {{"conv2_1", 128}, {"conv2_2", 128}},
                                                 {{"conv3_1", 256}, {"conv3_2", 256}, {"conv3_3", 256}},
                                                 {{"conv4_1", 512}, {"conv4_2", 512}, {"conv4_3", 512}},
                                                 {{"conv5_1", 512}, {"conv5_2", 512}, {"conv5_3", 512}}};
  std::vector<LayerGemm> out;
  std::size_t channels = o.input_channels;
  std::size_t side = o.grid;
  bool first = true;
  for (const auto& block : blocks) {
    for (const auto& conv : block) {
      const std::size_t cout = scaled(conv.out);
      const std::size_t p = o.batch * side * side;
      const std::size_t kc = channels * 9;
      out.push_back({conv.name, GemmPass::kForward, cout, p, kc, false, false});
      out.push_back({conv.name, GemmPass::kWeightGrad, cout, kc, p, false, true});
      if (!first) out.push_back({conv.name, GemmPass::kInputGrad, kc, p, cout, true, false});
      first = false;
      channels = cout;
    }
    side /= 2;
  }
  // Classifier on the (channels * side * side) features left after pooling.
  const std::size_t features = channels * side * side;
  const std::size_t hidden = scaled(o.fc_hidden);
  const std::vector<std::pair<std::size_t, std::size_t>> fcs = {
      {features, hidden}, {hidden, hidden}, {hidden, o.classes}};
  for (std::size_t i = 0; i < fcs.size(); ++i) {
    const std::string name = "fc" + std::to_string(i + 1);
    const auto [in, o_width] = fcs[i];
    out.push_back({name, GemmPass::kForward, o_width, o.batch, in, false, false});
    out.push_back({name, GemmPass::kWeightGrad, o_width, in, o.batch, false, true});
    out.push_back({name, GemmPass::kInputGrad, in, o.batch, o_width, true, false});
  }
  return out;
}

}  // namespace patchseg::bench
