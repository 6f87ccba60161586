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
//    "rounds": 3, "median_s": ..., "samples_per_s": ..., "gflops": ...,
//    "effective_peak_fraction": ..., "real_gflops": ..., "real_peak_fraction": ...}
// and with the peer the median over the rounds of each round's ratio:
//   {"bench": "vgg16_ratio", "mode": "train", "width": 1, "rounds": 3,
//    "opencl_over_torch": ...}
// ("resnet50" and "resnet50_ratio" for ResNet50).
// Training is one SGD step (forward, cross-entropy, backward, update);
// inference is one evaluation-mode forward pass with the logits read back.
//
// Two rates. "gflops" is the effective rate: the convolutions' and linear
// layers' multiply-adds by their definition (2 K C k^2 Ho Wo N per
// convolution; training 3 times the forward pass) over the time, whichever
// algorithm ran; Winograd runs fewer multiplications, so it can pass the
// machine's peak. "real_gflops" counts what the algorithms each layer ran
// execute (nn/layers/conv_flops.hpp: Winograd's transformed-domain GEMMs and
// its transforms, im2col's GEMMs and col2im sums, the direct kernel's taps;
// training without the first layer's input gradient, which is not computed).
// Both "_peak_fraction"s divide by the FMA peak of the CPU device's threads,
// measured once per run (cpu_fma_peak.hpp, the "kind": "cpu_peak" line; null
// on another device). Pools, batch norms, ReLUs, the loss and the update
// count no operations in either rate.
//
// Per layer (on by default; --no-profile skips it): after each timed
// measurement, as many steps again with the Network's layer timer set
// (nn/models/network.hpp), every layer pass run alone with the device
// drained around it. The layers' seconds need not add up to median_s: the
// drains cost a little, the loss and the update belong to no layer, and
// the steps are others. Then, after the per-network lines, one line per
// (mode, width, layer) with the median over
// the rounds of each round's median step:
//   {"bench": "vgg16_layer", "path": "opencl", "mode": "train", "width": 1,
//    "batch": 64, "rounds": 3, "index": 0, "layer": "conv1_1", "kind": "conv3x3",
//    "algorithm": "direct", "seconds": ..., "forward_s": ..., "backward_s": ...,
//    "share": ..., "effective_gflops": ..., "effective_peak_fraction": ...,
//    "real_gflops": ..., "real_peak_fraction": ...}
// "algorithm" (direct, im2col, winograd_f2x2, winograd_f4x4; gemm for a
// linear layer) is what the layer ran in that mode, the GEMM backend the
// setup line's; forward_s and backward_s in training only (each its own
// median, so their sum need not be "seconds"); "share" is the
// layer's part of the layers' summed seconds; the rates only for layers with
// products. Inference runs a convolution with the batch norm and ReLU after
// it as one pass, reported under the convolution (the fused layers have no
// line); ResNet50's residual sums are timed with the block's bn3, the sum of
// a block's input gradients with its conv1.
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
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "benchmarks/bench_json.hpp"
#include "benchmarks/bench_median.hpp"
#include "benchmarks/nn/cpu_fma_peak.hpp"
#include "host/cl/device_context.hpp"
#include "nn/gemm.hpp"
#include "nn/layers/conv2d.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/layers/conv_flops.hpp"
#include "nn/layers/global_avg_pool.hpp"
#include "nn/layers/linear.hpp"
#include "nn/layers/max_pool2x2.hpp"
#include "nn/layers/softmax_cross_entropy.hpp"
#include "nn/models/network.hpp"
#include "nn/openblas_kernels.hpp"
#include "nn/optim/sgd.hpp"
#include "tools/kernel_choice_options.hpp"
#include "tools/runtime_settings.hpp"

using namespace patchseg;
using namespace patchseg::nn;

namespace {

using patchseg::bench::cpu_fma_peak;
using patchseg::bench::FmaPeak;
using patchseg::bench::json_escape;
using patchseg::bench::median;

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// What a step in one mode runs of a layer: training a forward and a
// backward pass, inference a forward pass.
struct LayerWork {
  std::string algorithm;         // the convolution's (ConvKernel), "gemm" for a linear layer, "" for the rest
  double effective_flops = 0.0;  // the definition's multiply-adds x 2 (x 3 in training)
  double executed_flops = 0.0;   // what the algorithm executes (nn/layers/conv_flops.hpp)
};

// The work of every layer of `model` in `mode`, right after a forward pass
// in that mode (each convolution reports the algorithm it ran), following
// the grid side through the layers in order: pools and strided convolutions
// shrink it, and a ResNet50 projection (nn/models/resnet50.hpp) reads its
// block's input. Only convolutions and linear layers are counted.
std::vector<LayerWork> layer_work(const Network& model, int batch, Mode mode) {
  const bool train = mode == Mode::kTrain;
  const double passes = train ? 3.0 : 1.0;  // the effective count of forward, dW and dx
  std::vector<LayerWork> work;
  int side = model.options().input_size, block_input_side = side;
  for (const Network::NamedLayer& named : model.layers()) {
    const Layer* l = named.layer;
    const bool shortcut = ends_with(named.name, "_shortcut");
    if (ends_with(named.name, "_conv1")) block_input_side = side;
    const int in_side = shortcut ? block_input_side : side;
    LayerWork w;
    const auto add_conv = [&](ConvKernel kernel, const ConvShape& shape, bool input_gradient) {
      const ConvFlops f = executed_conv_flops(kernel, shape, input_gradient);
      w.algorithm = conv_kernel_name(kernel);
      w.effective_flops = passes * direct_conv_flops(shape);
      w.executed_flops = train ? f.forward + f.backward : f.forward;
    };
    if (const auto* c = dynamic_cast<const Conv3x3*>(l)) {
      add_conv(c->last_kernel(), {batch, c->in_channels(), c->out_channels(), in_side, in_side, 3, 1},
               c->input_gradient());
    } else if (const auto* c2 = dynamic_cast<const Conv2d*>(l)) {
      const Conv2dGeometry& g = c2->geometry();
      add_conv(ConvKernel::kIm2col,
               {batch, c2->in_channels(), c2->out_channels(), in_side, in_side, g.kernel_size, g.stride},
               c2->input_gradient());
      side = (in_side - 1) / g.stride + 1;
    } else if (const auto* f = dynamic_cast<const Linear*>(l)) {
      // One GEMM and the bias forward; dx and dW GEMMs and the bias
      // gradient's column sums backward.
      const double product = gemm_flops(static_cast<std::size_t>(batch), static_cast<std::size_t>(f->out_features()),
                                        static_cast<std::size_t>(f->in_features()));
      const double bias = static_cast<double>(batch) * f->out_features();
      w.algorithm = "gemm";
      w.effective_flops = passes * product;
      w.executed_flops = train ? 3.0 * product + 2.0 * bias : product + bias;
    } else if (dynamic_cast<const MaxPool2x2*>(l)) {
      side /= 2;
    } else if (dynamic_cast<const GlobalAvgPool*>(l)) {
      side = 1;
    }
    work.push_back(w);
  }
  return work;
}

// The whole step's effective and executed counts.
std::pair<double, double> step_flops(const std::vector<LayerWork>& work) {
  double effective = 0.0, executed = 0.0;
  for (const LayerWork& w : work) {
    effective += w.effective_flops;
    executed += w.executed_flops;
  }
  return {effective, executed};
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

// ", "<name>gflops": ..., "<name>peak_fraction": ..." for `flops` in
// `seconds` (the fraction null without a peak); "gflops" alone keeps its
// name for the effective rate of the per-network lines.
std::string rate_fields(const std::string& gflops_name, const std::string& fraction_name, double flops, double seconds,
                        const std::optional<FmaPeak>& peak) {
  const double gflops = flops / seconds * 1e-9;
  std::ostringstream out;
  out << ", \"" << gflops_name << "\": " << gflops << ", \"" << fraction_name << "\": ";
  if (peak) {
    out << gflops / peak->gflops;
  } else {
    out << "null";
  }
  return out.str();
}

void print_line(const std::string& bench, const std::string& path, const std::string& mode, double width, int batch,
                const std::string& extra, const std::vector<double>& seconds, std::pair<double, double> flops,
                const std::optional<FmaPeak>& peak) {
  const double m = median(seconds);
  std::cout << "{\"bench\": \"" << bench << "\", \"path\": \"" << path << "\", \"mode\": \"" << mode
            << "\", \"width\": " << width << ", \"batch\": " << batch << extra << ", \"median_s\": " << m
            << ", \"min_s\": " << *std::min_element(seconds.begin(), seconds.end())
            << ", \"samples_per_s\": " << batch / m;
  if (flops.first > 0) {
    std::cout << rate_fields("gflops", "effective_peak_fraction", flops.first, m, peak)
              << rate_fields("real_gflops", "real_peak_fraction", flops.second, m, peak);
  }
  std::cout << "}" << std::endl;
}

// One layer's profiled seconds in a step, per round the median over the
// round's steps.
struct LayerRounds {
  std::vector<double> forward, backward, total;
};

// Runs `steps` calls of `step` with the model's layer timer set (every layer
// pass alone, the device drained around it) and appends to `rounds`, for each
// layer that ran, the medians over the steps of its seconds.
template <typename Step>
void profile_steps(Network& model, int steps, Step step, std::vector<LayerRounds>& rounds) {
  const std::size_t layers = model.layers().size();
  rounds.resize(layers);
  std::vector<double> forward(layers), backward(layers);
  std::vector<bool> ran(layers, false);
  std::vector<std::vector<double>> forward_s(layers), backward_s(layers), total_s(layers);
  model.set_layer_timer([&](std::size_t layer, Network::Pass pass, double seconds) {
    (pass == Network::Pass::kForward ? forward : backward)[layer] += seconds;
    ran[layer] = true;
  });
  for (int i = 0; i < steps; ++i) {
    std::fill(forward.begin(), forward.end(), 0.0);
    std::fill(backward.begin(), backward.end(), 0.0);
    step();
    for (std::size_t l = 0; l < layers; ++l) {
      forward_s[l].push_back(forward[l]);
      backward_s[l].push_back(backward[l]);
      total_s[l].push_back(forward[l] + backward[l]);
    }
  }
  model.set_layer_timer({});
  for (std::size_t l = 0; l < layers; ++l) {
    if (!ran[l]) continue;
    rounds[l].forward.push_back(median(forward_s[l]));
    rounds[l].backward.push_back(median(backward_s[l]));
    rounds[l].total.push_back(median(total_s[l]));
  }
}

// What the per-layer lines of one (mode, width) print.
struct LayerProfile {
  std::vector<std::string> names, kinds;  // per layer
  std::vector<LayerWork> work;
  std::vector<LayerRounds> rounds;
};

void print_layers(const std::string& bench, const std::string& mode, double width, int batch, int rounds,
                  const LayerProfile& profile, const std::optional<FmaPeak>& peak) {
  double step_s = 0.0;  // the sum of the layers' medians
  for (const LayerRounds& r : profile.rounds)
    if (!r.total.empty()) step_s += median(r.total);
  for (std::size_t l = 0; l < profile.rounds.size(); ++l) {
    const LayerRounds& r = profile.rounds[l];
    if (r.total.empty()) continue;  // fused into the layer before it
    const double seconds = median(r.total);
    const LayerWork& w = profile.work[l];
    std::cout << "{\"bench\": \"" << bench << "_layer\", \"path\": \"opencl\", \"mode\": \"" << mode
              << "\", \"width\": " << width << ", \"batch\": " << batch << ", \"rounds\": " << rounds
              << ", \"index\": " << l << ", \"layer\": \"" << profile.names[l] << "\", \"kind\": \"" << profile.kinds[l]
              << "\"";
    if (!w.algorithm.empty()) std::cout << ", \"algorithm\": \"" << w.algorithm << "\"";
    std::cout << ", \"seconds\": " << seconds;
    if (mode == "train")
      std::cout << ", \"forward_s\": " << median(r.forward) << ", \"backward_s\": " << median(r.backward);
    std::cout << ", \"share\": " << seconds / step_s;
    if (w.effective_flops > 0 && seconds > 0) {
      std::cout << rate_fields("effective_gflops", "effective_peak_fraction", w.effective_flops, seconds, peak)
                << rate_fields("real_gflops", "real_peak_fraction", w.executed_flops, seconds, peak);
    }
    std::cout << "}" << std::endl;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"VGG16 or ResNet50 training and inference speed"};
  std::vector<double> widths = {1.0, 0.5, 0.25};
  int batch = 64, channels = 50, warmup = 1, iterations = 3, rounds = 3;
  bool batch_norm = true, profile = true;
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
  app.add_flag("--profile,!--no-profile", profile,
               "also time every layer alone (the device drained around each pass) in extra steps, for the "
               "per-layer lines (default on)");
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
    // The rates' ceiling, on the threads of the CPU device.
    const std::optional<FmaPeak> peak =
        context.info().type == "CPU" ? cpu_fma_peak(static_cast<int>(context.info().compute_units)) : std::nullopt;
    std::cout << "{\"bench\": \"" << bench
              << "\", \"kind\": \"cpu_peak\", \"threads\": " << context.info().compute_units
              << ", \"fma_isa\": " << (peak ? "\"" + peak->isa + "\"" : "null")
              << ", \"fma_peak_gflops\": " << (peak ? std::to_string(peak->gflops) : "null") << "}" << std::endl;
    RoundMedians medians;
    std::map<std::pair<std::string, double>, std::pair<double, double>> flops;  // of one step, per (mode, width)
    std::map<std::pair<std::string, double>, LayerProfile> profiles;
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
        const auto train_step = [&] {
          xent.forward(model.forward(x), labels);
          model.backward(xent.backward());
          sgd.step(params);
        };
        const auto inference_step = [&] { model.forward(x).download(); };
        // Per mode: timed steps, the layers' work in that mode, then the
        // profiled steps.
        const auto measure = [&](const std::string& mode_name, Mode mode, const auto& step) {
          model.set_mode(mode);
          const std::vector<double> seconds = time_steps(context, warmup, iterations, step);
          LayerProfile& p = profiles[{mode_name, width}];
          p.work = layer_work(model, batch, mode);
          flops[{mode_name, width}] = step_flops(p.work);
          if (p.names.empty()) {
            for (const Network::NamedLayer& l : model.layers()) {
              p.names.push_back(l.name);
              p.kinds.push_back(l.layer->name());
            }
          }
          if (profile) profile_steps(model, iterations, step, p.rounds);
          return seconds;
        };
        const auto train = measure("train", Mode::kTrain, train_step);
        const auto infer = measure("inference", Mode::kEval, inference_step);
        const std::string extra = round_field + ", \"parameters\": " + std::to_string(model.parameter_count());
        print_line(bench, "opencl", "train", width, batch, extra, train, flops[{"train", width}], peak);
        print_line(bench, "opencl", "inference", width, batch, extra, infer, flops[{"inference", width}], peak);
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
      print_line(bench, path, mode, width, batch, rounds_field, seconds,
                 path == "opencl" ? flops[{mode, width}] : std::pair<double, double>{}, peak);
    }
    for (const auto& [key, p] : profiles) print_layers(bench, key.first, key.second, batch, rounds, p, peak);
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
