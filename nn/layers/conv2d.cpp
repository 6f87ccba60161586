#include "nn/layers/conv2d.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "nn/gemm.hpp"
#include "nn/init.hpp"
#include "nn/reduction_work_group.hpp"

namespace patchseg::nn {

namespace {

using cl::set_args;

void reserve(cl::Buffer<float>& buffer, cl::DeviceContext& context, std::size_t size) {
  if (buffer.size() < size) buffer = cl::Buffer<float>(context, size);
}

}  // namespace

Conv2d::Conv2d(cl::DeviceContext& context, int in_channels, int out_channels, Conv2dGeometry geometry,
               std::uint64_t seed)
    : context_(&context), in_channels_(in_channels), out_channels_(out_channels), geometry_(geometry) {
  if (in_channels <= 0 || out_channels <= 0) {
    throw Error("convolution: channel counts must be positive, got " + std::to_string(in_channels) + " -> " +
                std::to_string(out_channels));
  }
  if (geometry.kernel_size < 1 || geometry.kernel_size % 2 == 0)
    throw Error("convolution: the kernel size must be odd and positive, got " + std::to_string(geometry.kernel_size));
  if (geometry.stride < 1)
    throw Error("convolution: the stride must be positive, got " + std::to_string(geometry.stride));
  const int k = geometry.kernel_size;
  const Shape w_shape{out_channels, in_channels, k, k};
  weight_ = {"weight", Tensor(context, w_shape, he_normal(w_shape.count(), in_channels * k * k, seed)),
             Tensor(context, w_shape)};
  const Shape b_shape{out_channels, 1, 1, 1};
  bias_ = {"bias", Tensor(context, b_shape, std::vector<float>(out_channels, 0.0f)), Tensor(context, b_shape)};
  unit_scale_ = Tensor(context, b_shape, std::vector<float>(out_channels, 1.0f));
  im2col_ = context.kernel("nn/conv2d.cl", "conv2d_im2col");
  col2im_ = context.kernel("nn/conv2d.cl", "conv2d_col2im");
  to_knp_ = context.kernel("nn/conv_layout.cl", "conv_nkp_to_knp");
  to_nkp_affine_ = context.kernel("nn/conv_layout.cl", "conv_knp_to_nkp_affine");
  row_sums_ = context.kernel("nn/bias.cl", "row_sums", reduction_build_options(context));
}

Shape Conv2d::output_shape(const Shape& input) const {
  if (input.c != in_channels_) {
    throw Error("convolution: input has " + std::to_string(input.c) + " channels, layer expects " +
                std::to_string(in_channels_));
  }
  const int s = geometry_.stride;
  return {input.n, out_channels_, input.h > 0 ? (input.h - 1) / s + 1 : 0, input.w > 0 ? (input.w - 1) / s + 1 : 0};
}

const Tensor& Conv2d::forward(const Tensor& input, Mode) {
  const Shape& s = input.shape();
  const Shape out = output_shape(s);
  input_ = &input;
  output_.ensure(*context_, out);
  const int columns = out.n * out.h * out.w;
  if (columns == 0) return output_;
  const int k = geometry_.kernel_size;
  const std::size_t rows = static_cast<std::size_t>(in_channels_) * k * k;
  reserve(lowered_, *context_, rows * columns);
  reserve(product_, *context_, static_cast<std::size_t>(out_channels_) * columns);
  set_args(im2col_, input.handle(), s.c, s.h, s.w, k, geometry_.stride, out.h, out.w, columns, lowered_.handle());
  context_->enqueue_3d(im2col_, out.h, s.c, s.n);
  gemm(Transpose::kNo, Transpose::kNo, out_channels_, columns, rows, 1.0f, weight_.value.buffer(), rows, lowered_,
       columns, 0.0f, product_, columns);
  set_args(to_nkp_affine_, product_.handle(), unit_scale_.handle(), bias_.value.handle(), 0, out_channels_,
           out.h * out.w, out.n, output_.handle());
  context_->enqueue_2d(to_nkp_affine_, out_channels_, out.n);
  return output_;
}

const Tensor& Conv2d::backward(const Tensor& output_grad) {
  if (input_ == nullptr) throw Error("convolution: backward before forward");
  const Shape& s = input_->shape();
  const Shape out = output_shape(s);
  require_shape(output_grad.shape(), out, "conv2d backward");
  if (input_gradient_) input_grad_.ensure(*context_, s);
  const int columns = out.n * out.h * out.w;
  input_ = nullptr;  // the lowered input now holds its gradient: a second backward needs a new forward
  if (columns == 0) {
    weight_.grad.fill(0.0f);
    bias_.grad.fill(0.0f);
    if (input_gradient_ && s.count() > 0) input_grad_.fill(0.0f);
    return input_grad_;
  }
  const int k = geometry_.kernel_size;
  const std::size_t rows = static_cast<std::size_t>(in_channels_) * k * k;
  // product_ = dY' = K x (N*Ho*Wo)
  set_args(to_knp_, output_grad.handle(), out_channels_, out.h * out.w, out.n, product_.handle());
  context_->enqueue_2d(to_knp_, out_channels_, out.n);
  const std::size_t group = reduction_work_group(*context_);
  set_args(row_sums_, product_.handle(), 0, columns, bias_.grad.handle());
  PATCHSEG_CL_CHECK(context_->queue().enqueueNDRangeKernel(row_sums_, ::cl::NullRange,
                                                           ::cl::NDRange(group * out_channels_), ::cl::NDRange(group)));
  // dW (K x C*k*k) = dY' * col^T
  gemm(Transpose::kNo, Transpose::kYes, out_channels_, rows, columns, 1.0f, product_, columns, lowered_, columns, 0.0f,
       weight_.grad.buffer(), rows);
  if (!input_gradient_) return input_grad_;
  // dcol (C*k*k x N*Ho*Wo) = W^T * dY', written over col
  gemm(Transpose::kYes, Transpose::kNo, rows, columns, out_channels_, 1.0f, weight_.value.buffer(), rows, product_,
       columns, 0.0f, lowered_, columns);
  set_args(col2im_, lowered_.handle(), s.c, s.h, s.w, k, geometry_.stride, out.h, out.w, columns, input_grad_.handle());
  context_->enqueue_3d(col2im_, s.h, s.c, s.n);
  return input_grad_;
}

}  // namespace patchseg::nn
