#include "nn/layers/spectral_diffusion.hpp"

#include <algorithm>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "nn/gemm.hpp"

namespace patchseg::nn {

SpectralDiffusion::SpectralDiffusion(cl::DeviceContext& context, const std::vector<float>& initial_times)
    : context_(&context), channels_(static_cast<int>(initial_times.size())) {
  if (initial_times.empty()) throw Error("spectral diffusion: needs at least one channel");
  if (std::any_of(initial_times.begin(), initial_times.end(), [](float t) { return !(t >= 0.0f); }))
    throw Error("spectral diffusion: diffusion times must be at least 0");
  const Shape shape{channels_, 1, 1, 1};
  time_ = {"time", Tensor(context, shape, initial_times), Tensor(context, shape)};
  scale_rows_ = context.kernel("nn/spectral_diffusion.cl", "spectral_diffusion_scale_rows");
  decay_ = context.kernel("nn/spectral_diffusion.cl", "spectral_diffusion_decay");
  time_grad_ = context.kernel("nn/spectral_diffusion.cl", "spectral_diffusion_time_grad");
}

void SpectralDiffusion::set_operator(const Tensor& basis, const Tensor& eigenvalues, const Tensor& mass) {
  const int v = static_cast<int>(mass.size());
  const int k = static_cast<int>(eigenvalues.size());
  if (v == 0 || k == 0 || basis.size() != static_cast<std::size_t>(v) * k) {
    throw Error("spectral diffusion: a basis of " + std::to_string(basis.size()) + " values does not match " +
                std::to_string(v) + " vertices x " + std::to_string(k) + " eigenpairs");
  }
  basis_ = &basis;
  eigenvalues_ = &eigenvalues;
  mass_ = &mass;
  vertices_ = v;
  eigenpairs_ = k;
}

Shape SpectralDiffusion::output_shape(const Shape& input) const {
  if (basis_ == nullptr) throw Error("spectral diffusion: no operator set");
  if (input.n != vertices_ || input.sample_size() != static_cast<std::size_t>(channels_)) {
    throw Error("spectral diffusion: input " + input.str() + " is not " + std::to_string(vertices_) + " vertices x " +
                std::to_string(channels_) + " channels");
  }
  return input;
}

const Tensor& SpectralDiffusion::forward(const Tensor& input, Mode) {
  const Shape out = output_shape(input.shape());
  input_ = &input;
  const std::size_t v = vertices_, k = eigenpairs_, c = channels_;
  weighted_.ensure(*context_, out);
  coeffs_.ensure(*context_, Shape{eigenpairs_, channels_, 1, 1});
  decayed_.ensure(*context_, coeffs_.shape());
  output_.ensure(*context_, out);
  PATCHSEG_CL_CHECK(scale_rows_.setArg(0, input.handle()));
  PATCHSEG_CL_CHECK(scale_rows_.setArg(1, mass_->handle()));
  PATCHSEG_CL_CHECK(scale_rows_.setArg(2, weighted_.handle()));
  PATCHSEG_CL_CHECK(scale_rows_.setArg(3, vertices_));
  PATCHSEG_CL_CHECK(scale_rows_.setArg(4, channels_));
  context_->enqueue_1d(scale_rows_, v * c);
  // S (K x C) = Phi^T (K x V) * (M x) (V x C)
  gemm(Transpose::kYes, Transpose::kNo, k, c, v, 1.0f, basis_->buffer(), k, weighted_.buffer(), c, 0.0f,
       coeffs_.buffer(), c);
  PATCHSEG_CL_CHECK(decay_.setArg(0, coeffs_.handle()));
  PATCHSEG_CL_CHECK(decay_.setArg(1, eigenvalues_->handle()));
  PATCHSEG_CL_CHECK(decay_.setArg(2, time_.value.handle()));
  PATCHSEG_CL_CHECK(decay_.setArg(3, decayed_.handle()));
  PATCHSEG_CL_CHECK(decay_.setArg(4, eigenpairs_));
  PATCHSEG_CL_CHECK(decay_.setArg(5, channels_));
  context_->enqueue_1d(decay_, k * c);
  // y (V x C) = Phi (V x K) * (D .* S) (K x C)
  gemm(Transpose::kNo, Transpose::kNo, v, c, k, 1.0f, basis_->buffer(), k, decayed_.buffer(), c, 0.0f, output_.buffer(),
       c);
  return output_;
}

const Tensor& SpectralDiffusion::backward(const Tensor& output_grad) {
  if (input_ == nullptr) throw Error("spectral diffusion: backward before forward");
  require_shape(output_grad.shape(), output_shape(input_->shape()), "spectral diffusion backward");
  const std::size_t v = vertices_, k = eigenpairs_, c = channels_;
  coeff_grad_.ensure(*context_, coeffs_.shape());
  decayed_grad_.ensure(*context_, coeffs_.shape());
  input_grad_.ensure(*context_, input_->shape());
  // G (K x C) = Phi^T (K x V) * dy (V x C)
  gemm(Transpose::kYes, Transpose::kNo, k, c, v, 1.0f, basis_->buffer(), k, output_grad.buffer(), c, 0.0f,
       coeff_grad_.buffer(), c);
  PATCHSEG_CL_CHECK(time_grad_.setArg(0, coeffs_.handle()));
  PATCHSEG_CL_CHECK(time_grad_.setArg(1, coeff_grad_.handle()));
  PATCHSEG_CL_CHECK(time_grad_.setArg(2, eigenvalues_->handle()));
  PATCHSEG_CL_CHECK(time_grad_.setArg(3, time_.value.handle()));
  PATCHSEG_CL_CHECK(time_grad_.setArg(4, time_.grad.handle()));
  PATCHSEG_CL_CHECK(time_grad_.setArg(5, eigenpairs_));
  PATCHSEG_CL_CHECK(time_grad_.setArg(6, channels_));
  context_->enqueue_1d(time_grad_, c);
  PATCHSEG_CL_CHECK(decay_.setArg(0, coeff_grad_.handle()));
  PATCHSEG_CL_CHECK(decay_.setArg(3, decayed_grad_.handle()));
  context_->enqueue_1d(decay_, k * c);
  // Phi (V x K) * (D .* G) (K x C), then M: into weighted_, free after forward.
  gemm(Transpose::kNo, Transpose::kNo, v, c, k, 1.0f, basis_->buffer(), k, decayed_grad_.buffer(), c, 0.0f,
       weighted_.buffer(), c);
  PATCHSEG_CL_CHECK(scale_rows_.setArg(0, weighted_.handle()));
  PATCHSEG_CL_CHECK(scale_rows_.setArg(2, input_grad_.handle()));
  context_->enqueue_1d(scale_rows_, v * c);
  return input_grad_;
}

void SpectralDiffusion::clamp_times() {
  std::vector<float> times = time_.value.download();
  for (float& t : times) t = std::max(t, 0.0f);
  time_.value.upload(times);
}

}  // namespace patchseg::nn
