// Speed of the network layers on an OpenCL device beside their plain C++
// references (nn/layers/reference/), on the benchmark shape of each op's
// description (tests/support/op_description.hpp) with the batch set by --batch.
// Each op's forward + backward pass is warmed up, repeated, and reported as
// the median; the reference runs the same pass in the same process.
//
// Output: one JSON line per (op, implementation) on stdout:
//   {"op":"conv3x3","impl":"opencl","shape":"n=2 c=64 ...","device":"...",
//    "median_s":..., "gflops":..., "reps":...}
//
//   bench_layers [--batch 2] [--reps 5] [--warmup 1] [--device SPEC] [--only OP]
//                [--no-reference]

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "host/cl/device_context.hpp"
#include "nn/init.hpp"
#include "nn/layers/batch_norm2d.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/layers/linear.hpp"
#include "nn/layers/max_pool2x2.hpp"
#include "nn/layers/reference/batch_norm2d_reference.hpp"
#include "nn/layers/reference/conv3x3_reference.hpp"
#include "nn/layers/reference/linear_reference.hpp"
#include "nn/layers/reference/max_pool2x2_reference.hpp"
#include "nn/layers/reference/relu_reference.hpp"
#include "nn/layers/relu.hpp"
#include "tests/support/op_description.hpp"
#include "tools/runtime_settings.hpp"

namespace {

using namespace patchseg::nn;
using Clock = std::chrono::steady_clock;

// Results of the reference passes are summed here so the compiler cannot drop them.
volatile double g_sink = 0.0;
template <typename V>
void consume(const V& values) {
  if (!values.empty()) g_sink = g_sink + static_cast<double>(values[values.size() / 2]);
}

double median_seconds(const std::function<void()>& pass, int warmup, int reps) {
  for (int i = 0; i < warmup; ++i) pass();
  std::vector<double> times;
  for (int i = 0; i < reps; ++i) {
    const auto start = Clock::now();
    pass();
    times.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

void report(const std::string& op, const std::string& impl, const OpCase& s, const std::string& device, double seconds,
            double flops, int reps) {
  std::cout << "{\"op\":\"" << op << "\",\"impl\":\"" << impl << "\",\"shape\":\"" << s.str() << "\",\"device\":\""
            << device << "\",\"median_s\":" << seconds << ",\"gflops\":" << flops / seconds * 1e-9
            << ",\"reps\":" << reps << "}\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Layer speed: OpenCL beside the C++ references"};
  int batch = 2, reps = 5, warmup = 1;
  std::string device_spec, only;
  bool no_reference = false;
  app.add_option("--batch", batch, "Mini-batch size of every op (default 2)");
  app.add_option("--reps", reps, "Timed repetitions (default 5)");
  app.add_option("--warmup", warmup, "Untimed repetitions first (default 1)");
  app.add_option("--device", device_spec, "OpenCL device: index or name substring");
  app.add_option("--only", only, "Only this op (conv3x3, linear, relu, max_pool2x2, batch_norm2d)");
  app.add_flag("--no-reference", no_reference, "Skip the reference timings");
  CLI11_PARSE(app, argc, argv);

  try {
    const patchseg::tools::RuntimeSettings settings = patchseg::tools::read_runtime_settings();
    patchseg::tools::apply_runtime_settings(settings);
    auto ctx = patchseg::cl::DeviceContext::from_options(settings.device_options(device_spec));
    const std::string device = ctx.info().name;
    auto wanted = [&](const std::string& name) { return only.empty() || only == name; };

    if (wanted("conv3x3")) {
      OpCase s = conv3x3_description().benchmark_case;
      s.n = batch;
      const double flops = 3 * conv3x3_description().flops(s);  // forward + two GEMMs back
      Conv3x3 conv(ctx, s.c, s.k);
      const Shape in{s.n, s.c, s.h, s.w};
      const auto xv = normal_values(in.count(), 1.0, 1);
      Tensor x(ctx, in, xv), dy(ctx, conv.output_shape(in), normal_values(conv.output_shape(in).count(), 1.0, 2));
      report("conv3x3", "opencl", s, device,
             median_seconds(
                 [&] {
                   conv.forward(x, Mode::kTrain);
                   conv.backward(dy);
                   ctx.finish();
                 },
                 warmup, reps),
             flops, reps);
      if (!no_reference) {
        const auto w = conv.weight().value.download(), b = conv.bias().value.download();
        const auto dyv = dy.download();
        report("conv3x3", "reference", s, device,
               median_seconds(
                   [&] {
                     const auto y = reference::conv3x3_forward(xv, s.n, s.c, s.h, s.w, w, b, s.k);
                     const auto g = reference::conv3x3_backward(xv, s.n, s.c, s.h, s.w, w, s.k, dyv);
                     consume(y);
                     consume(g.input);
                     consume(g.weight);
                   },
                   0, 1),
               flops, 1);
      }
    }
    if (wanted("linear")) {
      OpCase s = linear_description().benchmark_case;
      s.n = batch;
      const double flops = 3 * linear_description().flops(s);
      const int f = s.c * s.h * s.w;
      Linear fc(ctx, f, s.k);
      const Shape in{s.n, s.c, s.h, s.w};
      const auto xv = normal_values(in.count(), 1.0, 3);
      Tensor x(ctx, in, xv), dy(ctx, Shape{s.n, s.k, 1, 1}, normal_values(s.n * s.k, 1.0, 4));
      report("linear", "opencl", s, device,
             median_seconds(
                 [&] {
                   fc.forward(x, Mode::kTrain);
                   fc.backward(dy);
                   ctx.finish();
                 },
                 warmup, reps),
             flops, reps);
      if (!no_reference) {
        const auto w = fc.weight().value.download(), b = fc.bias().value.download();
        const auto dyv = dy.download();
        report("linear", "reference", s, device,
               median_seconds(
                   [&] {
                     consume(reference::linear_forward(xv, s.n, f, w, b, s.k));
                     consume(reference::linear_backward(xv, s.n, f, w, s.k, dyv).weight);
                   },
                   0, std::min(reps, 3)),
               flops, std::min(reps, 3));
      }
    }
    auto elementwise = [&](const OpDescription& op, Layer& layer, auto reference_pass) {
      OpCase s = op.benchmark_case;
      s.n = batch;
      const Shape in{s.n, s.c, s.h, s.w};
      const auto xv = normal_values(in.count(), 1.0, 5);
      const Shape out = layer.output_shape(in);
      Tensor x(ctx, in, xv), dy(ctx, out, normal_values(out.count(), 1.0, 6));
      const double flops = 2 * op.flops(s);
      report(op.name, "opencl", s, device,
             median_seconds(
                 [&] {
                   layer.forward(x, Mode::kTrain);
                   layer.backward(dy);
                   ctx.finish();
                 },
                 warmup, reps),
             flops, reps);
      if (!no_reference) {
        const auto dyv = dy.download();
        report(op.name, "reference", s, device, median_seconds([&] { reference_pass(s, xv, dyv); }, 1, reps), flops,
               reps);
      }
    };
    if (wanted("relu")) {
      Relu relu(ctx);
      elementwise(relu_description(), relu,
                  [](const OpCase&, const std::vector<float>& x, const std::vector<float>& dy) {
                    consume(reference::relu_forward(x));
                    consume(reference::relu_backward(x, dy));
                  });
    }
    if (wanted("max_pool2x2")) {
      MaxPool2x2 pool(ctx);
      elementwise(max_pool2x2_description(), pool,
                  [](const OpCase& s, const std::vector<float>& x, const std::vector<float>& dy) {
                    const auto r = reference::max_pool2x2_forward(x, s.n, s.c, s.h, s.w);
                    consume(r.output);
                    consume(reference::max_pool2x2_backward(r.argmax, dy, x.size()));
                  });
    }
    if (wanted("batch_norm2d")) {
      const OpCase b = batch_norm2d_description().benchmark_case;
      BatchNorm2d bn(ctx, b.c);
      elementwise(batch_norm2d_description(), bn,
                  [](const OpCase& s, const std::vector<float>& x, const std::vector<float>& dy) {
                    const std::vector<float> gamma(s.c, 1.0f), beta(s.c, 0.0f);
                    const std::vector<double> rm(s.c, 0.0), rv(s.c, 1.0);
                    const auto f =
                        reference::batch_norm2d_forward(x, s.n, s.c, s.h, s.w, gamma, beta, rm, rv, true, 1e-5, 0.1);
                    consume(f.output);
                    consume(reference::batch_norm2d_backward(x, s.n, s.c, s.h, s.w, gamma, f, true, 1e-5, dy).input);
                  });
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_layers: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
