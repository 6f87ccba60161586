// Speed of the GEMMs of one VGG16 training step (see vgg_gemm_shapes.hpp):
// CLBlast with its built-in parameters ("untuned"), CLBlast with the device's
// tuning store applied ("tuned", host/cl/clblast_tuning.hpp) and OpenBLAS's
// cblas_sgemm on the same shapes, in the same run, interleaved repetition by
// repetition so that load on the machine affects all three alike. Also the
// 1024^3 square case, and the CPU's measured FMA peak on OpenBLAS's threads
// (cpu_fma_peak.hpp), the ceiling of both on a CPU device.
//
// Output: JSON lines on stdout. One "setup" line (device, driver, tuning file,
// OpenBLAS core and the OPENBLAS_* environment), one "cpu_peak" line, one
// line per distinct GEMM
// (median seconds, GFLOP/s, ratios, the layers using it), one line per pass
// (forward, weight_grad, input_grad) summing the GEMMs of the whole network.
//
//   bench_vgg_gemm [--width 1|0.5|0.25] [--reps 5] [--warmup 1] [--device SPEC]
//                  [--no-square] [--only LAYER]

#include <cblas.h>
#include <clblast.h>
#include <CL/opencl.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "benchmarks/bench_json.hpp"
#include "benchmarks/bench_median.hpp"
#include "benchmarks/nn/cpu_fma_peak.hpp"
#include "benchmarks/nn/vgg_gemm_shapes.hpp"
#include "host/cl/cl_check.hpp"
#include "host/cl/clblast_tuning.hpp"
#include "host/cl/device_context.hpp"
#include "host/core/error.hpp"
#include "nn/openblas_kernels.hpp"
#include "tools/runtime_settings.hpp"

namespace {

using patchseg::bench::GemmPass;
using patchseg::bench::LayerGemm;

struct Options {
  double width = 1.0;
  int reps = 5;
  int warmup = 1;
  std::string device;
  bool square = true;
  std::string only;  // one layer name, or all
};

using patchseg::bench::json_escape;
using patchseg::bench::median;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// One GEMM shape with its operands on the host and the device.
class GemmCase {
 public:
  GemmCase(patchseg::cl::DeviceContext& context, const LayerGemm& g, std::mt19937& rng) : context_(context), g_(g) {
    std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
    a_.resize(g.m * g.k);
    b_.resize(g.k * g.n);
    for (auto& x : a_) x = dist(rng);
    for (auto& x : b_) x = dist(rng);
    c_.assign(g.m * g.n, 0.0f);
    auto buffer = [&](std::vector<float>& host, cl_mem_flags flags) {
      return PATCHSEG_CL_CHECK(
          ::cl::Buffer(context.context(), flags | CL_MEM_COPY_HOST_PTR, host.size() * sizeof(float), host.data()));
    };
    a_buf_ = buffer(a_, CL_MEM_READ_ONLY);
    b_buf_ = buffer(b_, CL_MEM_READ_ONLY);
    c_buf_ = buffer(c_, CL_MEM_READ_WRITE);
  }

  // Row-major leading dimensions of the stored (possibly transposed) operands.
  std::size_t lda() const { return g_.trans_a ? g_.m : g_.k; }
  std::size_t ldb() const { return g_.trans_b ? g_.k : g_.n; }

  double run_clblast() {
    const auto start = std::chrono::steady_clock::now();
    cl_command_queue queue = context_.queue()();
    const auto status = clblast::Gemm<float>(
        clblast::Layout::kRowMajor, g_.trans_a ? clblast::Transpose::kYes : clblast::Transpose::kNo,
        g_.trans_b ? clblast::Transpose::kYes : clblast::Transpose::kNo, g_.m, g_.n, g_.k, 1.0f, a_buf_(), 0, lda(),
        b_buf_(), 0, ldb(), 0.0f, c_buf_(), 0, g_.n, &queue, nullptr);
    patchseg::cl::check_cl_status(static_cast<int>(status), "clblast::Gemm<float>");
    context_.finish();
    return seconds_since(start);
  }

  double run_openblas() {
    const auto start = std::chrono::steady_clock::now();
    cblas_sgemm(CblasRowMajor, g_.trans_a ? CblasTrans : CblasNoTrans, g_.trans_b ? CblasTrans : CblasNoTrans,
                static_cast<int>(g_.m), static_cast<int>(g_.n), static_cast<int>(g_.k), 1.0f, a_.data(),
                static_cast<int>(lda()), b_.data(), static_cast<int>(ldb()), 0.0f, c_.data(), static_cast<int>(g_.n));
    return seconds_since(start);
  }

  // Largest |device C - OpenBLAS C| relative to the largest |OpenBLAS C|.
  double relative_difference_to_openblas() {
    std::vector<float> device(c_.size());
    PATCHSEG_CL_CHECK(
        context_.queue().enqueueReadBuffer(c_buf_, CL_TRUE, 0, device.size() * sizeof(float), device.data()));
    double diff = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < c_.size(); ++i) {
      diff = std::max(diff, double(std::abs(device[i] - c_[i])));
      scale = std::max(scale, double(std::abs(c_[i])));
    }
    return scale > 0.0 ? diff / scale : diff;
  }

 private:
  patchseg::cl::DeviceContext& context_;
  LayerGemm g_;
  std::vector<float> a_, b_, c_;
  ::cl::Buffer a_buf_, b_buf_, c_buf_;
};

struct Timing {
  double untuned = 0, tuned = 0, openblas = 0;  // median seconds
  double diff_untuned = 0, diff_tuned = 0;      // relative difference to OpenBLAS
};

Timing time_case(patchseg::cl::DeviceContext& context, const LayerGemm& g, patchseg::cl::ClblastTuning* tuning,
                 const Options& options, std::mt19937& rng) {
  GemmCase c(context, g, rng);
  const patchseg::cl::GemmShape shape{g.m, g.n, g.k};
  auto untuned = [&] {
    if (tuning) tuning->reset();
    return c.run_clblast();
  };
  auto tuned = [&] {
    if (tuning) tuning->prepare_gemm(shape);
    return c.run_clblast();
  };
  Timing t;
  // Warm-up (compiles the programs of both parameter sets), then a check of
  // each CLBlast result against OpenBLAS.
  for (int i = 0; i < options.warmup; ++i) {
    untuned();
    tuned();
    c.run_openblas();
  }
  c.run_openblas();
  untuned();
  t.diff_untuned = c.relative_difference_to_openblas();
  tuned();
  t.diff_tuned = c.relative_difference_to_openblas();
  std::vector<double> u, v, o;
  for (int r = 0; r < options.reps; ++r) {
    u.push_back(untuned());
    v.push_back(tuned());
    o.push_back(c.run_openblas());
  }
  t.untuned = median(u);
  t.tuned = median(v);
  t.openblas = median(o);
  return t;
}

std::string env_or_unset(const char* name) {
  const char* value = std::getenv(name);
  return value ? std::string("\"") + json_escape(value) + "\"" : "null";
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw patchseg::Error("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--width") {
      o.width = std::stod(next());
    } else if (a == "--reps") {
      o.reps = std::max(1, std::stoi(next()));
    } else if (a == "--warmup") {
      o.warmup = std::max(0, std::stoi(next()));
    } else if (a == "--device") {
      o.device = next();
    } else if (a == "--no-square") {
      o.square = false;
    } else if (a == "--only") {
      o.only = next();
    } else {
      throw patchseg::Error("unknown option " + a +
                            " (--width W --reps N --warmup N --device SPEC --no-square --only L)");
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parse(argc, argv);
    const patchseg::tools::RuntimeSettings settings = patchseg::tools::read_runtime_settings();
    patchseg::tools::apply_runtime_settings(settings);
    auto context = patchseg::cl::DeviceContext::from_options(settings.device_options(options.device));
    patchseg::cl::ClblastTuningOptions tuning_options;
    tuning_options.locations = settings.tuning;
    std::optional<patchseg::cl::ClblastTuning> tuning =
        patchseg::cl::ClblastTuning::for_device(context.device(), tuning_options);
    const auto& info = context.info();
    std::cout << "{\"bench\": \"vgg_gemm\", \"kind\": \"setup\", \"device\": \"" << json_escape(info.name)
              << "\", \"driver\": \"" << json_escape(info.driver_version)
              << "\", \"tuning_file\": " << (tuning ? "\"" + json_escape(tuning->file().string()) + "\"" : "null")
              << ", \"tuning_driver_matches\": " << (tuning && tuning->driver_matches() ? "true" : "false")
              << ", \"openblas_core\": \"" << json_escape(patchseg::nn::openblas_kernels_in_use())
              << "\", \"openblas_threads\": " << openblas_get_num_threads()
              << ", \"OPENBLAS_CORETYPE\": " << env_or_unset("OPENBLAS_CORETYPE")
              << ", \"OPENBLAS_L2_SIZE\": " << env_or_unset("OPENBLAS_L2_SIZE")
              << ", \"OPENBLAS_NUM_THREADS\": " << env_or_unset("OPENBLAS_NUM_THREADS")
              << ", \"width\": " << options.width << ", \"batch\": 64, \"reps\": " << options.reps
              << ", \"warmup\": " << options.warmup << "}" << std::endl;
    const int peak_threads = openblas_get_num_threads();
    const std::optional<patchseg::bench::FmaPeak> peak = patchseg::bench::cpu_fma_peak(peak_threads);
    std::cout << "{\"bench\": \"vgg_gemm\", \"kind\": \"cpu_peak\", \"threads\": " << peak_threads
              << ", \"fma_isa\": " << (peak ? "\"" + peak->isa + "\"" : "null")
              << ", \"fma_peak_gflops\": " << (peak ? std::to_string(peak->gflops) : "null") << "}" << std::endl;
    // The fraction of the peak a GEMM reached, or null without a peak.
    const auto of_peak = [&](double gflops) { return peak ? std::to_string(gflops / peak->gflops) : "null"; };
    if (!tuning) {
      std::cerr << "bench_vgg_gemm: no CLBlast tuning for \"" << info.name << "\": tuned equals untuned\n";
    }

    patchseg::bench::VggGemmOptions shapes_options;
    shapes_options.width = options.width;
    const auto all = patchseg::bench::vgg_gemm_shapes(shapes_options);
    // Distinct GEMMs (pass, m, n, k, transposes) with the layers using them.
    using Key = std::tuple<int, std::size_t, std::size_t, std::size_t, bool, bool>;
    std::map<Key, std::vector<std::string>> layers;
    std::vector<std::pair<Key, LayerGemm>> order;
    for (const auto& g : all) {
      if (!options.only.empty() && g.layer != options.only) continue;
      const Key key{static_cast<int>(g.pass), g.m, g.n, g.k, g.trans_a, g.trans_b};
      if (layers.find(key) == layers.end()) order.push_back({key, g});
      layers[key].push_back(g.layer);
    }
    std::vector<std::pair<std::string, LayerGemm>> cases;
    if (options.square) cases.push_back({"square", LayerGemm{"square", GemmPass::kForward, 1024, 1024, 1024}});
    std::mt19937 rng(12345);
    std::map<std::string, Timing> pass_totals;
    std::map<std::string, double> pass_flops;

    auto report = [&](const LayerGemm& g, const std::vector<std::string>& names, const Timing& t, bool counted) {
      const double flops = g.flops();
      std::ostringstream line;
      line << "{\"bench\": \"vgg_gemm\", \"kind\": \"gemm\", \"pass\": \""
           << (g.layer == "square" ? "square" : pass_name(g.pass)) << "\", \"layers\": [";
      for (std::size_t i = 0; i < names.size(); ++i) line << (i ? ", " : "") << "\"" << names[i] << "\"";
      line << "], \"m\": " << g.m << ", \"n\": " << g.n << ", \"k\": " << g.k
           << ", \"trans_a\": " << (g.trans_a ? "true" : "false") << ", \"trans_b\": " << (g.trans_b ? "true" : "false")
           << ", \"untuned_s\": " << t.untuned << ", \"tuned_s\": " << t.tuned << ", \"openblas_s\": " << t.openblas
           << ", \"untuned_gflops\": " << flops / t.untuned * 1e-9 << ", \"tuned_gflops\": " << flops / t.tuned * 1e-9
           << ", \"openblas_gflops\": " << flops / t.openblas * 1e-9
           << ", \"tuned_over_openblas\": " << t.openblas / t.tuned
           << ", \"tuned_over_untuned\": " << t.untuned / t.tuned
           << ", \"tuned_of_peak\": " << of_peak(flops / t.tuned * 1e-9)
           << ", \"openblas_of_peak\": " << of_peak(flops / t.openblas * 1e-9)
           << ", \"rel_diff_untuned\": " << t.diff_untuned << ", \"rel_diff_tuned\": " << t.diff_tuned << "}";
      std::cout << line.str() << std::endl;
      if (!counted) return;
      const double count = static_cast<double>(names.size());
      auto& total = pass_totals[pass_name(g.pass)];
      total.untuned += count * t.untuned;
      total.tuned += count * t.tuned;
      total.openblas += count * t.openblas;
      pass_flops[pass_name(g.pass)] += count * flops;
    };

    for (const auto& [name, g] : cases) {
      report(g, {name}, time_case(context, g, tuning ? &*tuning : nullptr, options, rng), false);
    }
    for (const auto& [key, g] : order) {
      report(g, layers[key], time_case(context, g, tuning ? &*tuning : nullptr, options, rng), true);
    }
    for (const auto& [pass, t] : pass_totals) {
      const double flops = pass_flops[pass];
      std::cout << "{\"bench\": \"vgg_gemm\", \"kind\": \"pass\", \"pass\": \"" << pass
                << "\", \"gflop\": " << flops * 1e-9 << ", \"untuned_s\": " << t.untuned << ", \"tuned_s\": " << t.tuned
                << ", \"openblas_s\": " << t.openblas << ", \"untuned_gflops\": " << flops / t.untuned * 1e-9
                << ", \"tuned_gflops\": " << flops / t.tuned * 1e-9
                << ", \"openblas_gflops\": " << flops / t.openblas * 1e-9
                << ", \"tuned_over_openblas\": " << t.openblas / t.tuned << "}" << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_vgg_gemm: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
