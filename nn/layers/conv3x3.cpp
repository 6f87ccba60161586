#include "nn/layers/conv3x3.hpp"

#include <algorithm>
#include <limits>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "host/core/named_values.hpp"
#include "nn/device_path.hpp"
#include "nn/gemm.hpp"
#include "nn/init.hpp"
#include "nn/reduction_work_group.hpp"

namespace patchseg::nn {
namespace {

// The direct kernels' register blocking for the device (docs/METHOD.md,
// "Convolution"). With 512-bit vectors (AVX-512, 32 registers) the rows
// kernel's 16 float16 accumulators take half of them, and the weight
// gradient's 10 accumulators are float16 too. Where a float16 takes two of
// the 16 registers (AVX2), 6 rows accumulators (12 registers) leave room for
// the two halves of the pixel vector and a broadcast weight (8 and 16 spill
// and ran 1.5-2 times slower), and the weight gradient's accumulators hold 8
// channels.
bool has_16_float_vectors(const cl::DeviceInfo& device) { return device.native_float_width >= 16; }

DirectKernelShape direct_kernel_shape(const cl::DeviceInfo& device) {
  if (has_16_float_vectors(device)) return {16, 16};
  return {6, 8};
}

// Where `auto` runs the direct kernel on a CPU device, measured layer by layer
// (docs/METHOD.md, "Convolution"): up to 64 x 64 channels, beyond which
// Winograd's GEMMs run near peak and their 2.25 times fewer multiply-adds win;
// with 8-float registers only while the image is small, since Winograd's GEMMs
// grow with it while the direct kernel's speed does not.
bool direct_wins(const cl::DeviceInfo& device, int in_channels, int out_channels, int height, int width) {
  const long long channel_product = static_cast<long long>(in_channels) * out_channels;
  if (channel_product > 64 * 64) return false;
  return has_16_float_vectors(device) || channel_product * height * width < 1024 * 1024;
}

using cl::set_args;

constexpr int kTileSlots = 16;     // the 4 x 4 tile of Winograd F(2x2, 3x3)
constexpr int kTileSlots4x4 = 36;  // the 6 x 6 tile of F(4x4, 3x3)
// The slot whose row of dM sums to the bias gradient: with A^T = [1 1 1 0;
// 0 1 -1 -1], A^T e_1 = (1, 1), so the sum of a 2 x 2 output tile of dY is
// (A dY A^T)[1][1], slot 4 * 1 + 1.
constexpr int kBiasSlot = 5;

// Elements from one Winograd slice (rows x columns) to the next: rounded up
// to 4 KiB and 128 bytes more, so the 16 values of a tile, one per slice,
// fall on different cache sets (kernels/nn/winograd.cl).
int tile_slice(std::size_t rows, std::size_t columns) {
  constexpr std::size_t kPage = 1024, kOffset = 32;  // floats
  const std::size_t slice = (rows * columns + kPage - 1) / kPage * kPage + kOffset;
  if (slice * kTileSlots > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error("3x3 convolution: Winograd buffers of " + std::to_string(slice * kTileSlots) +
                " floats exceed the kernels' int indexing; use a smaller batch");
  return static_cast<int>(slice);
}

// Where inference runs Winograd F(4x4, 3x3) instead of F(2x2), measured
// layer by layer (docs/METHOD.md, "Convolution"): its GEMMs are 1.8 times
// smaller, but its input transform costs more per input value, so it wins
// only where the channel product is large enough to pay for it, and not on
// 4 x 4 images, where a single tile holds most of its 36 slots in padding.
bool winograd4x4_wins(int in_channels, int out_channels, int height, int width) {
  return height % 4 == 0 && width % 4 == 0 && height >= 8 && width >= 8 &&
         static_cast<long long>(in_channels) * out_channels >= 2048;
}

// The process-wide choice (set by the entry points from PATCHSEG_CONV).
ConvAlgorithm& algorithm_choice() {
  static ConvAlgorithm choice = ConvAlgorithm::kAuto;
  return choice;
}

// Grows `buffer` to at least `size` elements (its contents are not kept).
void reserve(cl::Buffer<float>& buffer, cl::DeviceContext& context, std::size_t size) {
  if (buffer.size() < size) buffer = cl::Buffer<float>(context, size);
}

GemmBatch batch_of_slices(int a, int b, int c, int slices = kTileSlots) {
  return GemmBatch{static_cast<std::size_t>(slices), static_cast<std::size_t>(a), static_cast<std::size_t>(b),
                   static_cast<std::size_t>(c)};
}

}  // namespace

constexpr NamedValue<ConvAlgorithm> kAlgorithmNames[] = {{ConvAlgorithm::kAuto, "auto"},
                                                         {ConvAlgorithm::kIm2col, "im2col"},
                                                         {ConvAlgorithm::kWinograd, "winograd"},
                                                         {ConvAlgorithm::kWinograd2x2, "winograd2x2"},
                                                         {ConvAlgorithm::kDirect, "direct"}};

ConvAlgorithm parse_conv_algorithm(const std::string& name) {
  return value_named(kAlgorithmNames, name, "convolution algorithm");
}

const char* conv_algorithm_name(ConvAlgorithm algorithm) { return name_of(kAlgorithmNames, algorithm); }

ConvAlgorithm conv_algorithm() { return algorithm_choice(); }

void set_conv_algorithm(ConvAlgorithm algorithm) { algorithm_choice() = algorithm; }

Conv3x3::Conv3x3(cl::DeviceContext& context, int in_channels, int out_channels, std::uint64_t seed)
    : context_(&context), in_channels_(in_channels), out_channels_(out_channels) {
  if (in_channels <= 0 || out_channels <= 0) {
    throw Error("3x3 convolution: channel counts must be positive, got " + std::to_string(in_channels) + " -> " +
                std::to_string(out_channels));
  }
  const Shape w_shape{out_channels, in_channels, 3, 3};
  weight_ = {"weight", Tensor(context, w_shape, he_normal(w_shape.count(), in_channels * 9, seed)),
             Tensor(context, w_shape)};
  const Shape b_shape{out_channels, 1, 1, 1};
  bias_ = {"bias", Tensor(context, b_shape, std::vector<float>(out_channels, 0.0f)), Tensor(context, b_shape)};
  im2col_ = context.kernel("nn/im2col.cl", "im2col_3x3");
  col2im_ = context.kernel("nn/im2col.cl", "col2im_3x3");
  to_knp_ = context.kernel("nn/conv_layout.cl", "conv_nkp_to_knp");
  row_sums_ = context.kernel("nn/bias.cl", "row_sums", reduction_build_options(context));
  eval_affine_ = context.kernel("nn/conv_layout.cl", "conv_bn_eval_affine");
  to_nkp_affine_ = context.kernel("nn/conv_layout.cl", "conv_knp_to_nkp_affine");
  wino_weight_ = context.kernel("nn/winograd.cl", "winograd_weight_transform");
  wino_weight_grad_ = context.kernel("nn/winograd.cl", "winograd_weight_gradient");
  wino_input_ = context.kernel("nn/winograd.cl", "winograd_input_transform");
  wino_tile_grad_ = context.kernel("nn/winograd.cl", "winograd_tile_gradient");
  wino_input_grad_ = context.kernel("nn/winograd.cl", "winograd_input_gradient");
  wino_output_ = context.kernel("nn/winograd.cl", "winograd_output_transform");
  wino_output_grad_ = context.kernel("nn/winograd.cl", "winograd_output_gradient");
  wino4_weight_ = context.kernel("nn/winograd4.cl", "winograd4_weight_transform");
  wino4_input_ = context.kernel("nn/winograd4.cl", "winograd4_input_transform");
  wino4_output_ = context.kernel("nn/winograd4.cl", "winograd4_output_transform");
  set_direct_kernel_shape(direct_kernel_shape(context.info()));
  unit_scale_ = Tensor(context, Shape{in_channels, 1, 1, 1}, std::vector<float>(in_channels, 1.0f));
  zero_offset_ = Tensor(context, Shape{in_channels, 1, 1, 1}, std::vector<float>(in_channels, 0.0f));
  scale_ = Tensor(context, b_shape);
  offset_ = Tensor(context, b_shape);
  weight_slice_ = tile_slice(out_channels, in_channels);
  const std::size_t slots = static_cast<std::size_t>(kTileSlots) * weight_slice_;
  winograd_weight_ = cl::Buffer<float>(context, slots);
  winograd_weight_grad_ = cl::Buffer<float>(context, slots);
}

Shape Conv3x3::output_shape(const Shape& input) const {
  if (input.c != in_channels_) {
    throw Error("3x3 convolution: input has " + std::to_string(input.c) + " channels, layer expects " +
                std::to_string(in_channels_));
  }
  return {input.n, out_channels_, input.h, input.w};
}

void Conv3x3::set_affine(BatchNorm2d* bn) {
  if (bn == nullptr) {
    scale_.fill(1.0f);
    offset_.buffer().copy_from(bias_.value.buffer());
    return;
  }
  set_args(eval_affine_, bn->gamma().value.handle(), bn->beta().value.handle(), bn->running_mean().handle(),
           bn->running_var().handle(), bn->options().eps, bias_.value.handle(), out_channels_, scale_.handle(),
           offset_.handle());
  context_->enqueue_1d(eval_affine_, out_channels_);
}

void Conv3x3::convolve(const Tensor& input, bool relu, bool inference) {
  const Shape& s = input.shape();
  const ConvAlgorithm algorithm = conv_algorithm();
  const bool winograd = algorithm != ConvAlgorithm::kIm2col && s.h % 2 == 0 && s.w % 2 == 0;
  const int relu_flag = relu ? 1 : 0;
  const bool direct =
      algorithm == ConvAlgorithm::kDirect || (algorithm == ConvAlgorithm::kAuto && takes_cpu_path(context_->info()) &&
                                              direct_wins(context_->info(), in_channels_, out_channels_, s.h, s.w));
  if (direct) {
    kernel_ = ConvKernel::kDirect;
    run_direct(input, false, scale_, offset_, relu_flag, output_);
    return;
  }
  if (winograd) {
    const bool tiles4x4 = inference && (algorithm == ConvAlgorithm::kWinograd
                                            ? s.h % 4 == 0 && s.w % 4 == 0
                                            : algorithm == ConvAlgorithm::kAuto &&
                                                  winograd4x4_wins(in_channels_, out_channels_, s.h, s.w));
    kernel_ = tiles4x4 ? ConvKernel::kWinograd4x4 : ConvKernel::kWinograd2x2;
    winograd_forward(input, tiles4x4 ? 4 : 2, relu_flag);
    return;
  }
  kernel_ = ConvKernel::kIm2col;
  const int columns = s.n * s.h * s.w;
  const std::size_t rows = static_cast<std::size_t>(in_channels_) * 9;
  reserve(lowered_, *context_, rows * columns);
  reserve(product_, *context_, static_cast<std::size_t>(out_channels_) * columns);
  set_args(im2col_, input.handle(), s.c, s.h, s.w, columns, lowered_.handle());
  context_->enqueue_3d(im2col_, s.h, s.c, s.n);
  gemm(Transpose::kNo, Transpose::kNo, out_channels_, columns, rows, 1.0f, weight_.value.buffer(), rows, lowered_,
       columns, 0.0f, product_, columns);
  set_args(to_nkp_affine_, product_.handle(), scale_.handle(), offset_.handle(), relu_flag, out_channels_, s.h * s.w,
           s.n, output_.handle());
  context_->enqueue_2d(to_nkp_affine_, out_channels_, s.n);
}

void Conv3x3::winograd_forward(const Tensor& input, int tile, int relu_flag) {
  const Shape& s = input.shape();
  const bool large = tile == 4;
  const int slots = large ? kTileSlots4x4 : kTileSlots;
  ::cl::Kernel& weight_transform = large ? wino4_weight_ : wino_weight_;
  ::cl::Kernel& input_transform = large ? wino4_input_ : wino_input_;
  ::cl::Kernel& output_transform = large ? wino4_output_ : wino_output_;
  cl::Buffer<float>& weights = large ? winograd4x4_weight_ : winograd_weight_;
  const int columns = s.n * (s.h / tile) * (s.w / tile);
  const int v_slice = tile_slice(in_channels_, columns), m_slice = tile_slice(out_channels_, columns);
  reserve(lowered_, *context_, static_cast<std::size_t>(slots) * v_slice);
  reserve(product_, *context_, static_cast<std::size_t>(slots) * m_slice);
  reserve(weights, *context_, static_cast<std::size_t>(slots) * weight_slice_);
  set_args(weight_transform, weight_.value.handle(), out_channels_, in_channels_, weight_slice_, weights.handle());
  context_->enqueue_2d(weight_transform, in_channels_, out_channels_);
  set_args(input_transform, input.handle(), s.c, s.h, s.w, columns, v_slice, lowered_.handle());
  context_->enqueue_3d(input_transform, s.h / tile, s.c, s.n);
  gemm_batched(Transpose::kNo, Transpose::kNo, out_channels_, columns, in_channels_, 1.0f, weights, in_channels_,
               lowered_, columns, 0.0f, product_, columns, batch_of_slices(weight_slice_, v_slice, m_slice, slots));
  set_args(output_transform, product_.handle(), scale_.handle(), offset_.handle(), relu_flag, out_channels_, s.h, s.w,
           columns, m_slice, output_.handle());
  context_->enqueue_3d(output_transform, s.h / tile, out_channels_, s.n);
}

void Conv3x3::set_direct_kernel_shape(const DirectKernelShape& shape) {
  if (shape.row_channels < 1 || shape.row_channels > kDirectBlock)
    throw Error("3x3 convolution: a direct rows work-item holds 1 to 16 output channels, not " +
                std::to_string(shape.row_channels));
  if (shape.gradient_lanes != 8 && shape.gradient_lanes != 16)
    throw Error("3x3 convolution: the direct weight gradient runs on 8 or 16 lanes, not " +
                std::to_string(shape.gradient_lanes));
  direct_shape_ = shape;
  // Every kernel from the one program built with these options, so the file
  // is compiled once per shape.
  const std::string options =
      "-DROW_CHANNELS=" + std::to_string(shape.row_channels) + " -DGRAD_LANES=" + std::to_string(shape.gradient_lanes);
  const auto direct_kernel = [&](const char* name) { return context_->kernel("nn/direct_conv.cl", name, options); };
  direct_pad_ = direct_kernel("direct_conv_pad_input");
  direct_weight_layout_ = direct_kernel("direct_conv_weights");
  direct_forward_ = direct_kernel("direct_conv_forward");
  direct_forward_rows_ = direct_kernel("direct_conv_forward_rows");
  direct_grad_layout_ = direct_kernel("direct_conv_grad_layout");
  direct_weight_partials_ = direct_kernel("direct_conv_weight_partials");
  direct_weight_grad_ = direct_kernel("direct_conv_weight_gradient");
}

int Conv3x3::padded_channels(int channels) { return (channels + kDirectBlock - 1) / kDirectBlock * kDirectBlock; }

void Conv3x3::run_direct(const Tensor& input, bool adjoint, const Tensor& scale, const Tensor& offset, int relu_flag,
                         Tensor& output) {
  constexpr int kPixels = 8;  // direct_conv.cl's DIRECT_PIXELS
  // Work-groups of a few pixel groups: PoCL's own choice vectorizes across
  // work-items and runs the kernel's vector code 1.5-2 times slower.
  constexpr std::size_t kGroupsPerWorkGroup = 4;
  const Shape& s = input.shape();
  const int from = adjoint ? out_channels_ : in_channels_, to = adjoint ? in_channels_ : out_channels_;
  const std::size_t padded_count = static_cast<std::size_t>(s.n) * from * (s.h + 2) * (s.w + 2);
  if (padded_count > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error("3x3 convolution: a padded input of " + std::to_string(padded_count) +
                " floats exceeds the direct kernel's int indexing; use a smaller batch");
  const int padded_to = padded_channels(to);
  reserve(padded_, *context_, padded_count);
  // A last rows block that does not divide padded_to reads (and
  // discards) weights past the end: kDirectBlock floats of slack.
  reserve(direct_weight_, *context_, static_cast<std::size_t>(from) * 9 * padded_to + kDirectBlock);
  set_args(direct_pad_, input.handle(), s.h, s.w, padded_.handle());
  context_->enqueue_2d(direct_pad_, s.h + 2, static_cast<std::size_t>(s.n) * from);
  set_args(direct_weight_layout_, weight_.value.handle(), out_channels_, in_channels_, padded_to, adjoint ? 1 : 0,
           direct_weight_.handle());
  context_->enqueue_2d(direct_weight_layout_, padded_to, from);
  const int pixels = s.n * s.h * s.w;
  const bool rows = s.w % 16 == 0 || (s.w == 8 && s.h % 2 == 0);
  ::cl::Kernel& kernel = rows ? direct_forward_rows_ : direct_forward_;
  const std::size_t group_pixels = rows ? 16 : kPixels;
  const int channel_block = rows ? direct_shape_.row_channels : kDirectBlock;
  const std::size_t groups = (static_cast<std::size_t>(pixels) + group_pixels - 1) / group_pixels;
  set_args(kernel, padded_.handle(), direct_weight_.handle(), scale.handle(), offset.handle(), relu_flag, from, to,
           padded_to, s.h, s.w, pixels, output.handle());
  context_->enqueue_2d(kernel, (groups + kGroupsPerWorkGroup - 1) / kGroupsPerWorkGroup * kGroupsPerWorkGroup,
                       (padded_to + channel_block - 1) / channel_block, kGroupsPerWorkGroup, 1);
}

const Tensor& Conv3x3::forward(const Tensor& input, Mode) {
  const Shape out_shape = output_shape(input.shape());
  const Shape& s = input.shape();
  input_ = &input;
  output_.ensure(*context_, out_shape);
  if (s.n * s.h * s.w == 0) return output_;
  set_affine(nullptr);
  convolve(input, false, false);
  return output_;
}

const Tensor& Conv3x3::forward_eval_bn_relu(const Tensor& input, BatchNorm2d* bn) {
  const Shape out_shape = output_shape(input.shape());
  if (bn != nullptr && bn->channels() != out_channels_) {
    throw Error("3x3 convolution: a batch norm of " + std::to_string(bn->channels()) + " channels after " +
                std::to_string(out_channels_) + " output channels");
  }
  const Shape& s = input.shape();
  input_ = nullptr;  // the output is not the convolution's: no backward from here
  output_.ensure(*context_, out_shape);
  if (s.n * s.h * s.w == 0) return output_;
  set_affine(bn);
  convolve(input, true, true);
  return output_;
}

const Tensor& Conv3x3::backward(const Tensor& output_grad) {
  if (input_ == nullptr) throw Error("3x3 convolution: backward before forward");
  const Shape& s = input_->shape();
  require_shape(output_grad.shape(), output_shape(s), "conv3x3 backward");
  if (input_gradient_) input_grad_.ensure(*context_, s);
  if (s.n * s.h * s.w == 0) {
    weight_.grad.fill(0.0f);
    bias_.grad.fill(0.0f);
  } else if (kernel_ == ConvKernel::kDirect) {
    backward_direct(output_grad, s);
  } else if (kernel_ == ConvKernel::kWinograd2x2) {
    backward_winograd(output_grad, s);
  } else {
    backward_im2col(output_grad, s);
  }
  input_ = nullptr;  // the lowered input now holds its gradient: a second backward needs a new forward
  return input_grad_;
}

void Conv3x3::sum_bias_gradient(int offset, int columns) {
  const std::size_t group = reduction_work_group(*context_);
  set_args(row_sums_, product_.handle(), offset, columns, bias_.grad.handle());
  PATCHSEG_CL_CHECK(context_->queue().enqueueNDRangeKernel(row_sums_, ::cl::NullRange,
                                                           ::cl::NDRange(group * out_channels_), ::cl::NDRange(group)));
}

void Conv3x3::backward_im2col(const Tensor& output_grad, const Shape& s) {
  const int columns = s.n * s.h * s.w;
  const std::size_t rows = static_cast<std::size_t>(in_channels_) * 9;
  // product_ = dY' = K x (N*HW)
  set_args(to_knp_, output_grad.handle(), out_channels_, s.h * s.w, s.n, product_.handle());
  context_->enqueue_2d(to_knp_, out_channels_, s.n);
  sum_bias_gradient(0, columns);
  // dW (K x C*9) = dY' (K x NHW) * col^T
  gemm(Transpose::kNo, Transpose::kYes, out_channels_, rows, columns, 1.0f, product_, columns, lowered_, columns, 0.0f,
       weight_.grad.buffer(), rows);
  if (!input_gradient_) return;
  // dcol (C*9 x NHW) = W^T * dY', written over col
  gemm(Transpose::kYes, Transpose::kNo, rows, columns, out_channels_, 1.0f, weight_.value.buffer(), rows, product_,
       columns, 0.0f, lowered_, columns);
  set_args(col2im_, lowered_.handle(), s.c, s.h, s.w, columns, input_grad_.handle());
  context_->enqueue_3d(col2im_, s.h, s.c, s.n);
}

void Conv3x3::backward_direct(const Tensor& output_grad, const Shape& s) {
  const int padded_out = padded_channels(out_channels_), blocks = padded_out / direct_shape_.gradient_lanes;
  const int plane = s.h * s.w;
  const std::size_t pixels = static_cast<std::size_t>(s.n) * plane;
  reserve(output_grad_by_pixel_, *context_, pixels * padded_out);
  // Chunks of whole images of at least 1024 pixels each: enough work per
  // work-item on small images, few partial sums to reduce.
  constexpr int kChunkPixels = 1024;
  const int images = std::max(1, (kChunkPixels + plane - 1) / plane);
  const int chunks = (s.n + images - 1) / images;
  reserve(weight_partials_, *context_, static_cast<std::size_t>(chunks) * in_channels_ * 9 * padded_out);
  reserve(bias_partials_, *context_, static_cast<std::size_t>(chunks) * padded_out);
  set_args(direct_grad_layout_, output_grad.handle(), out_channels_, plane, padded_out, output_grad_by_pixel_.handle());
  context_->enqueue_1d(direct_grad_layout_, pixels);
  // padded_ still holds the forward's zero-bordered input.
  set_args(direct_weight_partials_, padded_.handle(), output_grad_by_pixel_.handle(), in_channels_, padded_out, s.h,
           s.w, s.n, images, weight_partials_.handle(), bias_partials_.handle());
  context_->enqueue_2d(direct_weight_partials_, in_channels_, static_cast<std::size_t>(chunks) * blocks, 1, 1);
  set_args(direct_weight_grad_, weight_partials_.handle(), bias_partials_.handle(), out_channels_, in_channels_,
           padded_out, chunks, weight_.grad.handle(), bias_.grad.handle());
  context_->enqueue_2d(direct_weight_grad_, out_channels_, in_channels_);
  // Last: the adjoint overwrites padded_ with the zero-bordered dY.
  if (input_gradient_) run_direct(output_grad, true, unit_scale_, zero_offset_, 0, input_grad_);
}

void Conv3x3::backward_winograd(const Tensor& output_grad, const Shape& s) {
  const int columns = s.n * (s.h / 2) * (s.w / 2);
  const int v_slice = tile_slice(in_channels_, columns), m_slice = tile_slice(out_channels_, columns);
  // dM = A dY A^T per tile
  set_args(wino_output_grad_, output_grad.handle(), out_channels_, s.h, s.w, columns, m_slice, product_.handle());
  context_->enqueue_3d(wino_output_grad_, s.h / 2, out_channels_, s.n);
  sum_bias_gradient(kBiasSlot * m_slice, columns);
  // dU[xi] (K x C) = dM[xi] (K x NT) * V[xi]^T, then dW = G^T dU G
  gemm_batched(Transpose::kNo, Transpose::kYes, out_channels_, in_channels_, columns, 1.0f, product_, columns, lowered_,
               columns, 0.0f, winograd_weight_grad_, in_channels_, batch_of_slices(m_slice, v_slice, weight_slice_));
  set_args(wino_weight_grad_, winograd_weight_grad_.handle(), out_channels_, in_channels_, weight_slice_,
           weight_.grad.handle());
  context_->enqueue_2d(wino_weight_grad_, in_channels_, out_channels_);
  if (!input_gradient_) return;
  // dV[xi] (C x NT) = U[xi]^T dM[xi], over V; then B dV B^T per tile, gathered per pixel
  gemm_batched(Transpose::kYes, Transpose::kNo, in_channels_, columns, out_channels_, 1.0f, winograd_weight_,
               in_channels_, product_, columns, 0.0f, lowered_, columns,
               batch_of_slices(weight_slice_, m_slice, v_slice));
  set_args(wino_tile_grad_, lowered_.handle(), in_channels_, s.h / 2, s.w / 2, columns, v_slice);
  context_->enqueue_3d(wino_tile_grad_, s.h / 2, in_channels_, s.n);
  set_args(wino_input_grad_, lowered_.handle(), in_channels_, s.h, s.w, columns, v_slice, input_grad_.handle());
  context_->enqueue_3d(wino_input_grad_, s.h, in_channels_, s.n);
}

}  // namespace patchseg::nn
