#include "nn/layers/conv_flops.hpp"

#include <string>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"
#include "nn/gemm.hpp"

namespace patchseg::nn {
namespace {

constexpr NamedValue<ConvKernel> kKernelNames[] = {{ConvKernel::kDirect, "direct"},
                                                   {ConvKernel::kIm2col, "im2col"},
                                                   {ConvKernel::kWinograd2x2, "winograd_f2x2"},
                                                   {ConvKernel::kWinograd4x4, "winograd_f4x4"}};

int output_side(int side, int stride) { return (side - 1) / stride + 1; }

// (output position, tap) pairs along one dimension whose input coordinate
// i * stride + t - (taps - 1) / 2 falls inside 0 .. size - 1: the values a
// gather adds into that dimension's pixels (col2im, Winograd's input
// gradient), the zero border left out.
double inside_taps(int size, int outputs, int taps, int stride) {
  double count = 0.0;
  for (int i = 0; i < outputs; ++i)
    for (int t = 0; t < taps; ++t) {
      const int at = i * stride + t - (taps - 1) / 2;
      if (at >= 0 && at < size) count += 1.0;
    }
  return count;
}

void require(bool condition, ConvKernel kernel, const std::string& what) {
  if (!condition) throw Error(std::string("convolution FLOPs: ") + conv_kernel_name(kernel) + " " + what);
}

// F(2x2, 3x3), kernels/nn/winograd.cl, T = N (H/2) (W/2) tiles. Per (k, c):
// the weight transform G g G^T runs 3 columns then 4 rows through
// (g0, (g0+g1+g2)/2, (g0-g1+g2)/2, g2), 6 operations each: 42; its adjoint
// (winograd_weight_gradient) 4 rows then 3 columns of 3 + 2 + 3: 56. Per
// tile row of a channel, the input transform B^T d B takes 4 for the first
// column and 24 per tile (two new columns of 4, then 16 row sums). Per
// (k, tile): the output transform A^T m A takes 4 columns of 2 + 2 and 2 rows
// of two outputs at 2 adds and the affine map each (32); the output
// gradient A dY A^T 2 rows of 2 then 4 columns of 2 (12). Per (c, tile) the
// tile gradient B dV B^T takes 4 columns and 4 rows of 2 + 2 (32). The
// bias gradient sums one slot's row: K T. Each input pixel sums the tiles
// that cover it (4 x 4 tiles at stride 2: 2H - 2 row slots inside the
// image, 2W - 2 column slots).
ConvFlops winograd2x2_flops(const ConvShape& s, bool input_gradient) {
  const double n = s.batch, c = s.in_channels, k = s.out_channels, h = s.height, w = s.width;
  const double tiles = n * (h / 2) * (w / 2);
  const double products = 16.0 * gemm_flops(s.out_channels, static_cast<std::size_t>(tiles), s.in_channels);
  ConvFlops f;
  f.forward = 42.0 * k * c + c * n * (h / 2) * (4.0 + 24.0 * (w / 2)) + products + 32.0 * k * tiles;
  f.backward = 12.0 * k * tiles + k * tiles + products + 56.0 * k * c;
  if (input_gradient) {
    f.backward += products + 32.0 * c * tiles +
                  c * n * inside_taps(s.height, s.height / 2, 4, 2) * inside_taps(s.width, s.width / 2, 4, 2);
  }
  return f;
}

// F(4x4, 3x3), kernels/nn/winograd4.cl, T = N (H/4) (W/4) tiles. G takes 17
// operations per column of 3 (u0 1, u1 and u2 2 adds and a multiply, u3 and
// u4 3 multiplies and 2 adds), run 3 + 6 times per (k, c): 153. B^T takes 24
// per column of 6 (4 per output); the input transform runs it once for the
// first column of a tile row and 4 + 6 times per tile. A^T takes 13 per
// column (4 shared sums and differences, then 2 + 2 + 2 + 3), 6 + 4 times per
// (k, tile), plus the affine map of its 16 outputs: 162.
ConvFlops winograd4x4_flops(const ConvShape& s) {
  const double n = s.batch, c = s.in_channels, k = s.out_channels, h = s.height, w = s.width;
  const double tiles = n * (h / 4) * (w / 4);
  const double products = 36.0 * gemm_flops(s.out_channels, static_cast<std::size_t>(tiles), s.in_channels);
  return {153.0 * k * c + c * n * (h / 4) * 24.0 * (1.0 + 10.0 * (w / 4)) + products + 162.0 * k * tiles, 0.0};
}

}  // namespace

const char* conv_kernel_name(ConvKernel kernel) { return name_of(kKernelNames, kernel); }

double direct_conv_flops(const ConvShape& s) {
  const double outputs =
      static_cast<double>(s.batch) * output_side(s.height, s.stride) * output_side(s.width, s.stride);
  return 2.0 * s.out_channels * s.in_channels * s.kernel_size * s.kernel_size * outputs;
}

ConvFlops executed_conv_flops(ConvKernel kernel, const ConvShape& s, bool input_gradient) {
  const bool unit_3x3 = s.kernel_size == 3 && s.stride == 1;
  const int out_h = output_side(s.height, s.stride), out_w = output_side(s.width, s.stride);
  const double outputs = static_cast<double>(s.batch) * out_h * out_w;
  const double taps = direct_conv_flops(s);
  switch (kernel) {
    case ConvKernel::kDirect: {
      // kernels/nn/direct_conv.cl: every tap of the zero-bordered input and
      // the affine map (of the K channels: lanes of a last block of 16 past K
      // are not counted); backward the tap sums of dY against the input (dW)
      // and of dY (db), and dx by the same kernel on dY. The sums of the
      // per-chunk partials (under 1/1000 of dW's) are left out.
      require(unit_3x3, kernel, "runs 3 x 3 stride-1 convolutions only");
      ConvFlops f{taps + 2.0 * s.out_channels * outputs, taps + s.out_channels * outputs};
      if (input_gradient) f.backward += taps + 2.0 * s.in_channels * outputs;
      return f;
    }
    case ConvKernel::kIm2col: {
      // One GEMM W col and the affine map; backward the bias row sums, dW =
      // dY' col^T, and for dx dcol = W^T dY' and col2im's sums.
      ConvFlops f{taps + 2.0 * s.out_channels * outputs, s.out_channels * outputs + taps};
      if (input_gradient) {
        f.backward += taps + static_cast<double>(s.batch) * s.in_channels *
                                 inside_taps(s.height, out_h, s.kernel_size, s.stride) *
                                 inside_taps(s.width, out_w, s.kernel_size, s.stride);
      }
      return f;
    }
    case ConvKernel::kWinograd2x2:
      require(unit_3x3 && s.height % 2 == 0 && s.width % 2 == 0, kernel,
              "needs a 3 x 3 stride-1 convolution on even H and W");
      return winograd2x2_flops(s, input_gradient);
    case ConvKernel::kWinograd4x4:
      require(unit_3x3 && s.height % 4 == 0 && s.width % 4 == 0, kernel,
              "needs a 3 x 3 stride-1 convolution on H and W multiples of 4");
      return winograd4x4_flops(s);
  }
  throw Error("convolution FLOPs: unknown kernel");
}

}  // namespace patchseg::nn
