#include "nn/layers/linear.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "nn/gemm.hpp"
#include "nn/init.hpp"

namespace patchseg::nn {

Linear::Linear(cl::DeviceContext& context, int in_features, int out_features, std::uint64_t seed)
    : context_(&context), in_features_(in_features), out_features_(out_features) {
  if (in_features <= 0 || out_features <= 0) {
    throw Error("fully connected layer: feature counts must be positive, got " + std::to_string(in_features) + " -> " +
                std::to_string(out_features));
  }
  const Shape w_shape{out_features, in_features, 1, 1};
  weight_ = {"weight", Tensor(context, w_shape, he_normal(w_shape.count(), in_features, seed)),
             Tensor(context, w_shape)};
  const Shape b_shape{out_features, 1, 1, 1};
  bias_ = {"bias", Tensor(context, b_shape, std::vector<float>(out_features, 0.0f)), Tensor(context, b_shape)};
  bias_add_ = context.kernel("nn/bias.cl", "bias_add_rows");
  column_sums_ = context.kernel("nn/bias.cl", "column_sums");
}

Shape Linear::output_shape(const Shape& input) const {
  if (input.sample_size() != static_cast<std::size_t>(in_features_)) {
    throw Error("fully connected layer: input " + input.str() + " has " + std::to_string(input.sample_size()) +
                " features per sample, layer expects " + std::to_string(in_features_));
  }
  return {input.n, out_features_, 1, 1};
}

const Tensor& Linear::forward(const Tensor& input, Mode) {
  const Shape out = output_shape(input.shape());
  input_ = &input;
  output_.ensure(*context_, out);
  const int rows = input.shape().n;
  if (rows == 0) return output_;
  gemm(Transpose::kNo, Transpose::kYes, rows, out_features_, in_features_, 1.0f, input.buffer(), in_features_,
       weight_.value.buffer(), in_features_, 0.0f, output_.buffer(), out_features_);
  PATCHSEG_CL_CHECK(bias_add_.setArg(0, output_.handle()));
  PATCHSEG_CL_CHECK(bias_add_.setArg(1, bias_.value.handle()));
  PATCHSEG_CL_CHECK(bias_add_.setArg(2, rows));
  PATCHSEG_CL_CHECK(bias_add_.setArg(3, out_features_));
  context_->enqueue_1d(bias_add_, out.count());
  return output_;
}

const Tensor& Linear::backward(const Tensor& output_grad) {
  if (input_ == nullptr) throw Error("fully connected layer: backward before forward");
  require_shape(output_grad.shape(), output_shape(input_->shape()), "linear backward");
  input_grad_.ensure(*context_, input_->shape());
  const int rows = input_->shape().n;
  if (rows == 0) {
    weight_.grad.fill(0.0f);
    bias_.grad.fill(0.0f);
    return input_grad_;
  }
  // dx (N x F) = dy (N x O) * W (O x F)
  gemm(Transpose::kNo, Transpose::kNo, rows, in_features_, out_features_, 1.0f, output_grad.buffer(), out_features_,
       weight_.value.buffer(), in_features_, 0.0f, input_grad_.buffer(), in_features_);
  // dW (O x F) = dy^T (O x N) * x (N x F)
  gemm(Transpose::kYes, Transpose::kNo, out_features_, in_features_, rows, 1.0f, output_grad.buffer(), out_features_,
       input_->buffer(), in_features_, 0.0f, weight_.grad.buffer(), in_features_);
  PATCHSEG_CL_CHECK(column_sums_.setArg(0, output_grad.handle()));
  PATCHSEG_CL_CHECK(column_sums_.setArg(1, rows));
  PATCHSEG_CL_CHECK(column_sums_.setArg(2, out_features_));
  PATCHSEG_CL_CHECK(column_sums_.setArg(3, bias_.grad.handle()));
  context_->enqueue_1d(column_sums_, out_features_);
  return input_grad_;
}

}  // namespace patchseg::nn
