#pragma once
// DiffusionNet (Sharp et al. 2022) without the spatial-gradient features: a
// network over every vertex of a surface at once, through the surface's
// operator eigenbasis (nn/layers/spectral_diffusion.hpp):
//   first   linear F -> C per vertex
//   K x     h <- h + mlp2(relu(mlp1([h, diffusion(h)])))   mlp1 2C -> C, mlp2 C -> C
//   last    linear C -> classes per vertex (optionally + log of the input's
//           class probabilities: a correction of them)
// Input V x F per-vertex features, output V x classes logits (softmax is
// applied by the caller). The operator (basis V x E, eigenvalues E, mass V)
// is set per surface, with set_operator, before forward; the network knows
// nothing else of it, so any E works with the same weights.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "nn/layers/linear.hpp"
#include "nn/layers/relu.hpp"
#include "nn/layers/spectral_diffusion.hpp"

namespace patchseg::nn {

struct DiffusionNetOptions {
  int input_features = 39;  // set from the inputs: 8 class probabilities + 31 descriptors
  int width = 64;           // C; DiffusionNet's segmentation nets use 128, 64 is enough for 8 parts (docs/METHOD.md)
  int blocks = 4;           // K, DiffusionNet's default
  int classes = 8;
  // Initial diffusion times, spread log-evenly over the channels of every
  // block from the first to the last; in the units of 1 / eigenvalue (for a
  // surface of unit area: from a few edge lengths to the whole body).
  float min_initial_time = 1e-3f;
  float max_initial_time = 1.0f;
  std::uint64_t seed = 1;  // weight initialization
  // When set, the first `classes` input features are class probabilities p
  // and the logits are log(max(p, probability_floor)) + last(h), the last
  // layer starting at 0: the untrained network returns the classes it reads,
  // and training learns a correction of them (docs/METHOD.md, "The global
  // refinement").
  bool correct_input_probabilities = true;
  float probability_floor = 1e-6f;
};

// "diffusion_net features 39 width 64 blocks 4 classes 8"
std::string describe(const DiffusionNetOptions& options);

class DiffusionNet {
 public:
  // Throws patchseg::Error on a non-positive size or bad time range.
  DiffusionNet(cl::DeviceContext& context, const DiffusionNetOptions& options);
  ~DiffusionNet();
  DiffusionNet(const DiffusionNet&) = delete;
  DiffusionNet& operator=(const DiffusionNet&) = delete;

  const DiffusionNetOptions& options() const { return options_; }
  // The surface's operator; the tensors must outlive forward and backward.
  void set_operator(const Tensor& basis, const Tensor& eigenvalues, const Tensor& mass);
  // Logits V x classes x 1 x 1 of `input` (V x F), which must stay alive
  // until backward.
  const Tensor& forward(const Tensor& input, Mode mode);
  // From d loss / d logits, right after forward: every parameter's gradient.
  void backward(const Tensor& logits_grad);
  // Every parameter with a unique name ("first.weight", "block0.diffusion.time",
  // "block0.mlp1.bias", ..., "last.bias"), in a fixed order.
  std::vector<std::pair<std::string, Parameter*>> named_parameters();
  std::vector<Parameter*> parameters();
  // After an optimizer step: negative diffusion times back to 0.
  void clamp_times();

 private:
  struct Block;
  cl::DeviceContext* context_;
  DiffusionNetOptions options_;
  Linear first_, last_;
  std::vector<std::unique_ptr<Block>> blocks_;
  ::cl::Kernel add_log_inputs_;
};

}  // namespace patchseg::nn
