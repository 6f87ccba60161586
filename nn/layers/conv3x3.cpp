#include "nn/layers/conv3x3.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "nn/gemm.hpp"
#include "nn/init.hpp"
#include "nn/reduction_work_group.hpp"

namespace patchseg::nn {

Conv3x3::Conv3x3(cl::DeviceContext& context, int in_channels, int out_channels,
                 std::uint64_t seed)
    : context_(&context), in_channels_(in_channels), out_channels_(out_channels) {
  if (in_channels <= 0 || out_channels <= 0) {
    throw Error("conv3x3: channel counts must be positive, got " + std::to_string(in_channels) +
                " -> " + std::to_string(out_channels));
  }
  const Shape w_shape{out_channels, in_channels, 3, 3};
  weight_ = {"weight", Tensor(context, w_shape, he_normal(w_shape.count(), in_channels * 9, seed)),
             Tensor(context, w_shape)};
  const Shape b_shape{out_channels, 1, 1, 1};
  bias_ = {"bias", Tensor(context, b_shape, std::vector<float>(out_channels, 0.0f)),
           Tensor(context, b_shape)};
  im2col_ = context.kernel("nn/im2col.cl", "im2col_3x3");
  col2im_ = context.kernel("nn/im2col.cl", "col2im_3x3");
  to_nkp_bias_ = context.kernel("nn/conv_layout.cl", "conv_knp_to_nkp_bias");
  to_knp_ = context.kernel("nn/conv_layout.cl", "conv_nkp_to_knp");
  row_sums_ = context.kernel("nn/bias.cl", "row_sums", reduction_build_options(context));
  eval_affine_ = context.kernel("nn/conv_layout.cl", "conv_bn_eval_affine");
  to_nkp_affine_relu_ = context.kernel("nn/conv_layout.cl", "conv_knp_to_nkp_affine_relu");
  scale_ = Tensor(context, b_shape);
  offset_ = Tensor(context, b_shape);
}

Shape Conv3x3::output_shape(const Shape& input) const {
  if (input.c != in_channels_) {
    throw Error("conv3x3: input has " + std::to_string(input.c) + " channels, layer expects " +
                std::to_string(in_channels_));
  }
  return {input.n, out_channels_, input.h, input.w};
}

void Conv3x3::convolve(const Tensor& input) {
  const Shape& s = input.shape();
  const int columns = s.n * s.h * s.w;
  const std::size_t rows = static_cast<std::size_t>(in_channels_) * 9;
  if (col_.size() < rows * columns) col_ = cl::Buffer<float>(*context_, rows * columns);
  const std::size_t knp = static_cast<std::size_t>(out_channels_) * columns;
  if (knp_.size() < knp) knp_ = cl::Buffer<float>(*context_, knp);

  PATCHSEG_CL_CHECK(im2col_.setArg(0, input.handle()));
  PATCHSEG_CL_CHECK(im2col_.setArg(1, s.c));
  PATCHSEG_CL_CHECK(im2col_.setArg(2, s.h));
  PATCHSEG_CL_CHECK(im2col_.setArg(3, s.w));
  PATCHSEG_CL_CHECK(im2col_.setArg(4, columns));
  PATCHSEG_CL_CHECK(im2col_.setArg(5, col_.handle()));
  context_->enqueue_3d(im2col_, s.h, s.c, s.n);

  gemm(Transpose::kNo, Transpose::kNo, out_channels_, columns, rows, 1.0f,
       weight_.value.buffer(), rows, col_, columns, 0.0f, knp_, columns);
}

const Tensor& Conv3x3::forward(const Tensor& input, Mode) {
  const Shape out_shape = output_shape(input.shape());
  const Shape& s = input.shape();
  input_ = &input;
  output_.ensure(*context_, out_shape);
  if (s.n * s.h * s.w == 0) return output_;
  convolve(input);
  PATCHSEG_CL_CHECK(to_nkp_bias_.setArg(0, knp_.handle()));
  PATCHSEG_CL_CHECK(to_nkp_bias_.setArg(1, bias_.value.handle()));
  PATCHSEG_CL_CHECK(to_nkp_bias_.setArg(2, out_channels_));
  PATCHSEG_CL_CHECK(to_nkp_bias_.setArg(3, s.h * s.w));
  PATCHSEG_CL_CHECK(to_nkp_bias_.setArg(4, s.n));
  PATCHSEG_CL_CHECK(to_nkp_bias_.setArg(5, output_.handle()));
  context_->enqueue_2d(to_nkp_bias_, out_channels_, s.n);
  return output_;
}

const Tensor& Conv3x3::forward_eval_bn_relu(const Tensor& input, BatchNorm2d* bn) {
  const Shape out_shape = output_shape(input.shape());
  if (bn != nullptr && bn->channels() != out_channels_) {
    throw Error("conv3x3: a batch norm of " + std::to_string(bn->channels()) + " channels after " +
                std::to_string(out_channels_) + " output channels");
  }
  const Shape& s = input.shape();
  input_ = nullptr;  // the output is not the convolution's: no backward from here
  output_.ensure(*context_, out_shape);
  if (s.n * s.h * s.w == 0) return output_;
  if (bn == nullptr) {
    scale_.fill(1.0f);
    offset_.buffer().copy_from(bias_.value.buffer());
  } else {
    PATCHSEG_CL_CHECK(eval_affine_.setArg(0, bn->gamma().value.handle()));
    PATCHSEG_CL_CHECK(eval_affine_.setArg(1, bn->beta().value.handle()));
    PATCHSEG_CL_CHECK(eval_affine_.setArg(2, bn->running_mean().handle()));
    PATCHSEG_CL_CHECK(eval_affine_.setArg(3, bn->running_var().handle()));
    PATCHSEG_CL_CHECK(eval_affine_.setArg(4, bn->options().eps));
    PATCHSEG_CL_CHECK(eval_affine_.setArg(5, bias_.value.handle()));
    PATCHSEG_CL_CHECK(eval_affine_.setArg(6, out_channels_));
    PATCHSEG_CL_CHECK(eval_affine_.setArg(7, scale_.handle()));
    PATCHSEG_CL_CHECK(eval_affine_.setArg(8, offset_.handle()));
    context_->enqueue_1d(eval_affine_, out_channels_);
  }
  convolve(input);
  PATCHSEG_CL_CHECK(to_nkp_affine_relu_.setArg(0, knp_.handle()));
  PATCHSEG_CL_CHECK(to_nkp_affine_relu_.setArg(1, scale_.handle()));
  PATCHSEG_CL_CHECK(to_nkp_affine_relu_.setArg(2, offset_.handle()));
  PATCHSEG_CL_CHECK(to_nkp_affine_relu_.setArg(3, out_channels_));
  PATCHSEG_CL_CHECK(to_nkp_affine_relu_.setArg(4, s.h * s.w));
  PATCHSEG_CL_CHECK(to_nkp_affine_relu_.setArg(5, s.n));
  PATCHSEG_CL_CHECK(to_nkp_affine_relu_.setArg(6, output_.handle()));
  context_->enqueue_2d(to_nkp_affine_relu_, out_channels_, s.n);
  return output_;
}

const Tensor& Conv3x3::backward(const Tensor& output_grad) {
  if (input_ == nullptr) throw Error("conv3x3: backward before forward");
  const Shape& s = input_->shape();
  require_shape(output_grad.shape(), output_shape(s), "conv3x3 backward");
  const int plane = s.h * s.w;
  const int columns = s.n * plane;
  const std::size_t rows = static_cast<std::size_t>(in_channels_) * 9;
  if (input_gradient_) input_grad_.ensure(*context_, s);
  if (columns == 0) {
    weight_.grad.fill(0.0f);
    bias_.grad.fill(0.0f);
    return input_grad_;
  }

  // dY' = K x (N*HW)
  PATCHSEG_CL_CHECK(to_knp_.setArg(0, output_grad.handle()));
  PATCHSEG_CL_CHECK(to_knp_.setArg(1, out_channels_));
  PATCHSEG_CL_CHECK(to_knp_.setArg(2, plane));
  PATCHSEG_CL_CHECK(to_knp_.setArg(3, s.n));
  PATCHSEG_CL_CHECK(to_knp_.setArg(4, knp_.handle()));
  context_->enqueue_2d(to_knp_, out_channels_, s.n);

  // db[k] = sum of row k of dY'
  const std::size_t group = reduction_work_group(*context_);
  PATCHSEG_CL_CHECK(row_sums_.setArg(0, knp_.handle()));
  PATCHSEG_CL_CHECK(row_sums_.setArg(1, columns));
  PATCHSEG_CL_CHECK(row_sums_.setArg(2, bias_.grad.handle()));
  PATCHSEG_CL_CHECK(context_->queue().enqueueNDRangeKernel(
      row_sums_, ::cl::NullRange, ::cl::NDRange(group * out_channels_), ::cl::NDRange(group)));

  // dW (K x C*9) = dY' (K x NHW) * col^T
  gemm(Transpose::kNo, Transpose::kYes, out_channels_, rows, columns, 1.0f, knp_, columns, col_,
       columns, 0.0f, weight_.grad.buffer(), rows);
  if (!input_gradient_) {
    input_ = nullptr;
    return input_grad_;
  }
  // dcol (C*9 x NHW) = W^T * dY', written over col (no longer needed)
  gemm(Transpose::kYes, Transpose::kNo, rows, columns, out_channels_, 1.0f,
       weight_.value.buffer(), rows, knp_, columns, 0.0f, col_, columns);

  PATCHSEG_CL_CHECK(col2im_.setArg(0, col_.handle()));
  PATCHSEG_CL_CHECK(col2im_.setArg(1, s.c));
  PATCHSEG_CL_CHECK(col2im_.setArg(2, s.h));
  PATCHSEG_CL_CHECK(col2im_.setArg(3, s.w));
  PATCHSEG_CL_CHECK(col2im_.setArg(4, columns));
  PATCHSEG_CL_CHECK(col2im_.setArg(5, input_grad_.handle()));
  context_->enqueue_3d(col2im_, s.h, s.c, s.n);
  input_ = nullptr;  // col now holds dcol: a second backward needs a new forward
  return input_grad_;
}

}  // namespace patchseg::nn
