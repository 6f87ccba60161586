// VGG16 (or, with --arch resnet50, ResNet50) training and inference speed on
// the OpenCL device (the PoCL CPU device where there is no GPU) at several
// widths, batch 64 on C x 32 x 32 grids (C = 50 by default, the SWCA
// descriptors the bundled model reads), beside the same network in PyTorch
// (benchmarks/nn/torch_vgg16.py, the peer of both, run in the same invocation
// when --peer-python names a Python with torch).
// The measurements go in rounds: each round times every width on OpenCL and
// then, right after, on the peer, so a machine whose speed drifts slows both
// sides of a comparison alike. One JSON line per measurement and
// round on stdout, then per (path, mode, width) the median over the rounds:
//   {"bench": "vgg16", "path": "opencl", "mode": "train", "width": 1,
//    "rounds": 3, "median_s": ..., "samples_per_s": ..., "gflops": ...}
// and with the peer the median over the rounds of each round's ratio:
//   {"bench": "vgg16_ratio", "mode": "train", "width": 1, "rounds": 3,
//    "opencl_over_torch": ...}
// ("resnet50" and "resnet50_ratio" for ResNet50).
// Training is one SGD step (forward, cross-entropy, backward, update);
// inference is one evaluation-mode forward pass with the logits read back.
// The first line ("kind": "setup") names the device, the convolution algorithm
// (PATCHSEG_CONV) and the GEMM backend (PATCHSEG_GEMM) resolved for it.
// Few iterations by default: a width-1 training step takes seconds on a CPU.

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "benchmarks/bench_json.hpp"
#include "benchmarks/bench_median.hpp"
#include "host/cl/device_context.hpp"
#include "nn/gemm.hpp"
#include "nn/layers/batch_norm2d.hpp"
#include "nn/layers/conv2d.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/layers/global_avg_pool.hpp"
#include "nn/layers/linear.hpp"
#include "nn/layers/max_pool2x2.hpp"
#include "nn/layers/softmax_cross_entropy.hpp"
#include "nn/models/resnet50.hpp"
#include "nn/models/vgg16.hpp"
#include "nn/openblas_kernels.hpp"
#include "nn/optim/sgd.hpp"
#include "tools/kernel_choice_options.hpp"
#include "tools/runtime_settings.hpp"

using namespace patchseg;
using namespace patchseg::nn;

namespace {

using patchseg::bench::json_escape;
using patchseg::bench::median;

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Multiply-adds x 2 of one forward pass of the convolutions and linear
// layers, following the grid side through the layers in order: pools and
// strided convolutions shrink it, and a ResNet50 projection
// (nn/models/resnet50.hpp) reads its block's input.
double forward_flops(Network& model, int batch) {
  double flops = 0.0;
  int side = model.options().input_size, block_input_side = side;
  for (const Network::NamedLayer& named : model.layers()) {
    const Layer* l = named.layer;
    const bool shortcut = ends_with(named.name, "_shortcut");
    if (ends_with(named.name, "_conv1")) block_input_side = side;
    const int in_side = shortcut ? block_input_side : side;
    if (const auto* c = dynamic_cast<const Conv3x3*>(l)) {
      flops += 2.0 * c->out_channels() * c->in_channels() * 9.0 * in_side * in_side * batch;
    } else if (const auto* c2 = dynamic_cast<const Conv2d*>(l)) {
      const int k = c2->geometry().kernel_size, out_side = (in_side - 1) / c2->geometry().stride + 1;
      flops += 2.0 * c2->out_channels() * c2->in_channels() * k * k * out_side * out_side * batch;
      side = out_side;
    } else if (const auto* f = dynamic_cast<const Linear*>(l)) {
      flops += 2.0 * f->out_features() * f->in_features() * batch;
    } else if (dynamic_cast<const MaxPool2x2*>(l)) {
      side /= 2;
    } else if (dynamic_cast<const GlobalAvgPool*>(l)) {
      side = 1;
    }
  }
  return flops;
}

template <typename Step>
std::vector<double> time_steps(patchseg::cl::DeviceContext& context, int warmup, int iterations, Step step) {
  for (int i = 0; i < warmup; ++i) step();
  context.finish();
  std::vector<double> seconds;
  for (int i = 0; i < iterations; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    step();
    context.finish();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return seconds;
}

// Median seconds of each layer's forward and backward pass in training mode,
// and of each convolution's fused inference pass, the device drained around
// every call: where a training step's and an inference pass's time goes.
void profile_layers(patchseg::cl::DeviceContext& context, Vgg16& model, const Tensor& x, SoftmaxCrossEntropy& xent,
                    const std::vector<int>& labels, int iterations) {
  const auto& layers = model.layers();
  std::vector<std::vector<double>> forward_s(layers.size()), backward_s(layers.size());
  auto timed = [&](auto&& call) {
    context.finish();
    const auto t0 = std::chrono::steady_clock::now();
    call();
    context.finish();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  model.set_mode(Mode::kTrain);
  for (int it = 0; it < iterations; ++it) {
    const Tensor* h = &x;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      forward_s[i].push_back(timed([&] { h = &layers[i].layer->forward(*h, Mode::kTrain); }));
    }
    xent.forward(*h, labels);
    const Tensor* g = &xent.backward();
    for (std::size_t i = layers.size(); i-- > 0;) {
      backward_s[i].push_back(timed([&] { g = &layers[i].layer->backward(*g); }));
    }
  }
  // Inference fuses each convolution with the batch norm and ReLU after it
  // (Vgg16::forward): those passes alone, on the inputs an evaluation-mode
  // forward gave them.
  model.set_mode(Mode::kEval);
  model.forward(x);
  std::vector<std::vector<double>> inference_s(layers.size());
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t i = 0; i < layers.size(); ++i) {
      auto* conv = dynamic_cast<Conv3x3*>(layers[i].layer);
      if (conv == nullptr) continue;
      const Tensor& in = i == 0 ? x : *model.layer_output(i - 1);
      auto* bn = dynamic_cast<BatchNorm2d*>(layers.at(i + 1).layer);
      inference_s[i].push_back(timed([&] { conv->forward_eval_bn_relu(in, bn); }));
    }
  }
  for (std::size_t i = 0; i < layers.size(); ++i) {
    std::cout << "{\"bench\": \"vgg16_layer\", \"width\": " << model.options().width << ", \"layer\": \""
              << layers[i].name << "\", \"forward_ms\": " << 1e3 * median(forward_s[i])
              << ", \"backward_ms\": " << 1e3 * median(backward_s[i]);
    if (!inference_s[i].empty()) std::cout << ", \"inference_ms\": " << 1e3 * median(inference_s[i]);
    std::cout << "}" << std::endl;
  }
}

// Median seconds of one step, per (path, mode, width), one entry per round.
using RoundMedians = std::map<std::tuple<std::string, std::string, double>, std::vector<double>>;

// Runs the peer on one width, copying its output to stdout, and records the
// median seconds it reports. Returns false when the peer failed.
bool run_peer(const std::string& command, RoundMedians& medians) {
  std::cout.flush();
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return false;
  std::string line;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe.get()) != nullptr) {
    line += buffer;
    if (line.back() != '\n') continue;
    std::cout << line << std::flush;
    const nlohmann::json row = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (row.is_object() && row.contains("mode") && row.contains("median_s")) {
      medians[{"torch", row["mode"].get<std::string>(), row["width"].get<double>()}].push_back(
          row["median_s"].get<double>());
    }
    line.clear();
  }
  return pclose(pipe.release()) == 0;
}

void print_line(const std::string& bench, const std::string& path, const std::string& mode, double width, int batch,
                const std::string& extra, const std::vector<double>& seconds, double flops) {
  const double m = median(seconds);
  std::cout << "{\"bench\": \"" << bench << "\", \"path\": \"" << path << "\", \"mode\": \"" << mode
            << "\", \"width\": " << width << ", \"batch\": " << batch << extra << ", \"median_s\": " << m
            << ", \"min_s\": " << *std::min_element(seconds.begin(), seconds.end())
            << ", \"samples_per_s\": " << batch / m;
  if (flops > 0) std::cout << ", \"gflops\": " << flops / m * 1e-9;
  std::cout << "}" << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"VGG16 or ResNet50 training and inference speed"};
  std::vector<double> widths = {1.0, 0.5, 0.25};
  int batch = 64, channels = 50, warmup = 1, iterations = 3, rounds = 3;
  bool batch_norm = true, profile = false;
  std::string arch = "vgg16", device_spec, peer_python,
              peer_script = PATCHSEG_SOURCE_DIR "/benchmarks/nn/torch_vgg16.py";
  app.add_option("--arch", arch, "network: vgg16 or resnet50")
      ->check(CLI::IsMember({"vgg16", "resnet50"}))
      ->capture_default_str();
  app.add_option("--widths", widths, "width multipliers")->expected(1, 16);
  app.add_option("--batch", batch, "mini-batch size");
  app.add_option("--channels", channels, "input channels (50: the SWCA descriptors of models/default.psm)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--warmup", warmup, "untimed steps per measurement");
  app.add_option("--iterations", iterations, "timed steps per measurement");
  app.add_option("--rounds", rounds, "rounds of measurements, OpenCL and the peer in turn")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--batch-norm", batch_norm, "batch normalization after each convolution (VGG16)");
  app.add_flag("--profile", profile,
               "also time every layer's forward and backward pass, and each convolution's inference pass (VGG16)");
  app.add_option("--device", device_spec, "OpenCL device (see patchseg devices)");
  app.add_option("--peer-python", peer_python, "a Python with torch: runs the PyTorch peer too");
  app.add_option("--peer-script", peer_script, "the PyTorch peer script");
  patchseg::tools::RuntimeSettings settings;
  try {
    settings = patchseg::tools::read_runtime_settings();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  patchseg::tools::add_kernel_choice_options(app, settings);
  CLI11_PARSE(app, argc, argv);
  const std::string& bench = arch;

  try {
    patchseg::tools::apply_runtime_settings(settings);
    patchseg::cl::DeviceContext context =
        patchseg::cl::DeviceContext::from_options(settings.device_options(device_spec));
    std::cout << "{\"bench\": \"" << bench << "\", \"kind\": \"setup\", \"device\": \""
              << json_escape(context.info().name) << "\", \"batch\": " << batch << ", \"input\": [" << channels
              << ", 32, 32], \"batch_norm\": " << (batch_norm ? "true" : "false") << ", \"warmup\": " << warmup
              << ", \"iterations\": " << iterations << ", \"rounds\": " << rounds << ", \"conv_algorithm\": \""
              << conv_algorithm_name(conv_algorithm()) << "\", \"gemm_backend\": \""
              << gemm_backend_name(resolved_gemm_backend(context)) << "\", \"openblas_kernels\": \""
              << json_escape(openblas_kernels_in_use()) << "\"}" << std::endl;
    RoundMedians medians;
    std::map<double, double> flops;  // of one training step, per width
    bool peer_ok = true;
    for (int round = 1; round <= rounds; ++round) {
      const std::string round_field = ", \"round\": " + std::to_string(round);
      for (const double width : widths) {
        NetworkOptions o;
        o.architecture = parse_architecture(arch);
        o.input_channels = channels;
        o.width = width;
        o.batch_norm = batch_norm;
        const std::unique_ptr<Network> network = make_network(context, o);
        Network& model = *network;
        SoftmaxCrossEntropy xent(context);
        Sgd sgd(context);
        const Shape in = model.input_shape(batch);
        std::vector<float> host(in.count());
        for (std::size_t i = 0; i < host.size(); ++i) host[i] = static_cast<float>((i * 7919) % 2001) / 1000.0f - 1.0f;
        const Tensor x(context, in, host);
        std::vector<int> labels(batch);
        for (int i = 0; i < batch; ++i) labels[i] = i % o.classes;
        const std::vector<Parameter*> params = model.parameters();
        auto* vgg16 = dynamic_cast<Vgg16*>(&model);
        if (profile && round == 1 && vgg16 != nullptr) profile_layers(context, *vgg16, x, xent, labels, iterations);

        model.set_mode(Mode::kTrain);
        const auto train = time_steps(context, warmup, iterations, [&] {
          xent.forward(model.forward(x), labels);
          model.backward(xent.backward());
          sgd.step(params);
        });
        const double fwd = forward_flops(model, batch);
        flops[width] = fwd;
        model.set_mode(Mode::kEval);
        const auto infer = time_steps(context, warmup, iterations, [&] { model.forward(x).download(); });
        const std::string extra = round_field + ", \"parameters\": " + std::to_string(model.parameter_count());
        print_line(bench, "opencl", "train", width, batch, extra, train, 3.0 * fwd);
        print_line(bench, "opencl", "inference", width, batch, extra, infer, fwd);
        medians[{"opencl", "train", width}].push_back(median(train));
        medians[{"opencl", "inference", width}].push_back(median(infer));

        if (!peer_python.empty() && peer_ok) {
          std::ostringstream command;
          command << "'" << peer_python << "' '" << peer_script << "' --batch " << batch << " --channels " << channels
                  << " --warmup " << warmup << " --iterations " << iterations << (batch_norm ? "" : " --no-batch-norm")
                  << " --widths " << width << " --round " << round << " --arch " << arch;
          peer_ok = run_peer(command.str(), medians);
          if (!peer_ok)
            std::cout << "{\"bench\": \"" << bench << "\", \"path\": \"torch\", \"error\": \"peer failed\"}"
                      << std::endl;
        }
      }
    }
    if (peer_python.empty()) {
      std::cout << "{\"bench\": \"" << bench
                << "\", \"path\": \"torch\", \"skipped\": "
                   "\"no --peer-python given\"}"
                << std::endl;
    }
    const std::string rounds_field = ", \"rounds\": " + std::to_string(rounds);
    for (const auto& [key, seconds] : medians) {
      const auto& [path, mode, width] = key;
      const double step_flops = path != "opencl" ? 0.0 : mode == "train" ? 3.0 * flops[width] : flops[width];
      print_line(bench, path, mode, width, batch, rounds_field, seconds, step_flops);
    }
    for (const auto& [key, ours] : medians) {
      const auto& [path, mode, width] = key;
      const auto peer = medians.find({"torch", mode, width});
      if (path != "opencl" || peer == medians.end() || peer->second.size() != ours.size()) continue;
      std::vector<double> ratios;  // OpenCL samples/s over the peer's, round by round
      for (std::size_t r = 0; r < ours.size(); ++r) ratios.push_back(peer->second[r] / ours[r]);
      std::cout << "{\"bench\": \"" << bench << "_ratio\", \"mode\": \"" << mode << "\", \"width\": " << width
                << rounds_field << ", \"opencl_over_torch\": " << median(ratios) << "}" << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_vgg16: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
