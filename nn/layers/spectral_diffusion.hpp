#pragma once
// Diffusion of per-vertex features for a learned time per channel, in a
// truncated eigenbasis of an operator (DiffusionNet, Sharp et al. 2022):
//   y = Phi diag_c(exp(-lambda t_c)) Phi^T M x
// x V x C (any V x C x 1 x 1), Phi V x K basis (M-orthonormal columns),
// lambda K eigenvalues (>= 0), M V diagonal mass, t C times (parameter
// "time"); y has x's shape. A time below 0 acts as 0 (no diffusion) and gets
// no gradient, so an optimizer step that crosses 0 should be followed by
// clamp_times(). Forward: S = Phi^T (M x) and y = Phi (D .* S) are GEMMs
// (nn/gemm.hpp), D[k][c] = exp(-lambda_k t_c). Backward with G = Phi^T dy:
//   dx = M Phi (D .* G),  dt_c = -sum_k lambda_k D[k][c] S[k][c] G[k][c].
// The operator is an input of the mesh, not of the layer: set_operator before
// forward, for every mesh. Units: t in the units of 1 / lambda.

#include <vector>

#include "nn/layers/layer.hpp"

namespace patchseg::nn {

class SpectralDiffusion final : public Layer {
 public:
  // `initial_times`: one time per channel (>= 0; their count is the channels).
  SpectralDiffusion(cl::DeviceContext& context, const std::vector<float>& initial_times);

  // basis V x K, eigenvalues K, mass V (any shapes of those counts); they
  // must stay alive and unchanged while forward and backward use them.
  // Throws patchseg::Error when the counts disagree.
  void set_operator(const Tensor& basis, const Tensor& eigenvalues, const Tensor& mass);

  std::string name() const override { return "spectral_diffusion"; }
  Shape output_shape(const Shape& input) const override;
  const Tensor& forward(const Tensor& input, Mode mode) override;
  const Tensor& backward(const Tensor& output_grad) override;
  std::vector<Parameter*> parameters() override { return {&time_}; }

  int channels() const { return channels_; }
  Parameter& time() { return time_; }  // C x 1 x 1 x 1
  // Sets every negative time to 0 (on the host: C values).
  void clamp_times();

 private:
  cl::DeviceContext* context_;
  int channels_;
  Parameter time_;
  const Tensor* basis_ = nullptr;
  const Tensor* eigenvalues_ = nullptr;
  const Tensor* mass_ = nullptr;
  int vertices_ = 0, eigenpairs_ = 0;
  const Tensor* input_ = nullptr;
  Tensor weighted_, coeffs_, decayed_, output_;    // M x, S, D .* S, y
  Tensor coeff_grad_, decayed_grad_, input_grad_;  // G, D .* G, dx
  ::cl::Kernel scale_rows_, decay_, time_grad_;
};

}  // namespace patchseg::nn
