// The per-device CLBlast tuning store: file round trip, rejection of malformed
// files (the message names the file), search folders, import of the tuners'
// output, and on the default OpenCL device: a GEMM with tuned parameters
// applied equals the untuned one and a double-precision loop nest within the
// float error bound.

#include <catch2/catch.hpp>

#include <clblast.h>
#include <CL/opencl.hpp>

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "host/cl/cl_check.hpp"
#include "host/cl/clblast_tuner_output.hpp"
#include "host/cl/clblast_tuning.hpp"
#include "host/cl/device_context.hpp"
#include "host/core/error.hpp"
#include "tests/support/test_settings.hpp"

namespace fs = std::filesystem;
using patchseg::cl::ClblastKernelTuning;
using patchseg::cl::ClblastTuning;
using patchseg::cl::ClblastTuningStore;
using patchseg::cl::GemmShape;

namespace {

// Error bound of a float dot product of length k against the exact one:
// |fl(c) - c| <= gamma_k * sum |a||b| with gamma_k ~ k * 2^-24; twice
// FLT_EPSILON per term leaves a factor 4 for reordering and FMA.
constexpr double kGemmErrorPerTerm = 2.0 * FLT_EPSILON;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("patchseg_clblast_tuning_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// A valid Xgemm configuration that differs from CLBlast's defaults.
ClblastKernelTuning test_xgemm(GemmShape shape = {}) {
  ClblastKernelTuning e;
  e.kernel = "Xgemm";
  e.parameters = {{"GEMMK", 0}, {"KREG", 1},  {"KWG", 16},  {"KWI", 2},  {"MDIMA", 8}, {"MDIMC", 8},
                  {"MWG", 32},  {"NDIMB", 8}, {"NDIMC", 8}, {"NWG", 32}, {"SA", 1},    {"SB", 1},
                  {"STRM", 0},  {"STRN", 0},  {"VWM", 2},   {"VWN", 2}};
  e.shape = shape;
  e.time_ms = 1.5;
  e.source = "test";
  return e;
}

ClblastKernelTuning test_xgemm_direct() {
  ClblastKernelTuning e;
  e.kernel = "XgemmDirect";
  e.parameters = {{"KWID", 2}, {"MDIMAD", 8}, {"MDIMCD", 8}, {"NDIMBD", 8}, {"NDIMCD", 8},
                  {"PADA", 1}, {"PADB", 1},   {"VWMD", 2},   {"VWND", 2},   {"WGD", 16}};
  return e;
}

ClblastKernelTuning entry(const std::string& kernel, std::map<std::string, std::size_t> p) {
  ClblastKernelTuning e;
  e.kernel = kernel;
  e.parameters = std::move(p);
  return e;
}

void require_equal(const ClblastTuningStore& a, const ClblastTuningStore& b) {
  REQUIRE(a.device_name == b.device_name);
  REQUIRE(a.driver_version == b.driver_version);
  REQUIRE(a.platform_name == b.platform_name);
  REQUIRE(a.kernels.size() == b.kernels.size());
  for (std::size_t i = 0; i < a.kernels.size(); ++i) {
    INFO("entry " << i);
    CHECK(a.kernels[i].kernel == b.kernels[i].kernel);
    CHECK(a.kernels[i].precision == b.kernels[i].precision);
    CHECK(a.kernels[i].parameters == b.kernels[i].parameters);
    CHECK(a.kernels[i].shape == b.kernels[i].shape);
    CHECK(a.kernels[i].time_ms == b.kernels[i].time_ms);
    CHECK(a.kernels[i].source == b.kernels[i].source);
  }
}

std::string device_name_of(const ::cl::Device& device) {
  std::string name = device.getInfo<CL_DEVICE_NAME>();
  while (!name.empty() && name.back() == '\0') name.pop_back();
  return name;
}

}  // namespace

TEST_CASE("clblast tuning store round-trips through its file", "[clblast_tuning]") {
  ClblastTuningStore store;
  store.device_name = "pthread-haswell-AMD EPYC";
  store.driver_version = "3.1+debian";
  store.platform_name = "Portable Computing Language";
  store.kernels.push_back(test_xgemm({512, 512, 512}));
  store.kernels.push_back(test_xgemm({64, 4096, 576}));
  store.kernels.push_back(entry("Copy", {{"COPY_DIMX", 8}, {"COPY_DIMY", 16}, {"COPY_VW", 4}, {"COPY_WPT", 1}}));
  store.kernels.back().precision = clblast::Precision::kDouble;
  const fs::path file = temp_dir("roundtrip") / "sub" / "store.json";
  patchseg::cl::write_clblast_tuning(store, file);
  require_equal(patchseg::cl::read_clblast_tuning(file), store);

  // Merging replaces the entry of the same kernel, precision and shape only.
  auto faster = test_xgemm({512, 512, 512});
  faster.parameters["MWG"] = 64;
  patchseg::cl::merge_clblast_tuning(store, faster);
  REQUIRE(store.kernels.size() == 3);
  CHECK(store.kernels[0].parameters.at("MWG") == 64);
  patchseg::cl::merge_clblast_tuning(store, test_xgemm({256, 256, 256}));
  CHECK(store.kernels.size() == 4);
}

TEST_CASE("imported entries update a device's store, refused for another device's", "[clblast_tuning]") {
  const fs::path file = temp_dir("update") / "store.json";
  fs::remove(file);
  const ClblastTuningStore first =
      patchseg::cl::update_clblast_tuning(file, "device A", "1.0", "platform", {test_xgemm({512, 512, 512})}, false);
  CHECK(first.kernels.size() == 1);
  auto faster = test_xgemm({512, 512, 512});
  faster.parameters["MWG"] = 64;
  const ClblastTuningStore merged = patchseg::cl::update_clblast_tuning(file, "device A", "1.1", "platform",
                                                                        {faster, test_xgemm({64, 64, 64})}, false);
  REQUIRE(merged.kernels.size() == 2);
  CHECK(merged.driver_version == "1.1");
  CHECK(merged.kernels[0].parameters.at("MWG") == 64);
  require_equal(patchseg::cl::read_clblast_tuning(file), merged);
  try {
    patchseg::cl::update_clblast_tuning(file, "device B", "1.0", "platform", {faster}, false);
    FAIL("another device's store was merged into");
  } catch (const patchseg::InputError& e) {
    CHECK(e.path() == file.string());
    CHECK(std::string(e.what()).find("holds the tuning of \"device A\"") != std::string::npos);
  }
  const ClblastTuningStore replaced =
      patchseg::cl::update_clblast_tuning(file, "device B", "2.0", "platform", {faster}, true);
  CHECK(replaced.device_name == "device B");
  CHECK(replaced.kernels.size() == 1);
  const std::string text = patchseg::cl::describe(faster);
  CHECK(text.rfind("Xgemm (precision 32) at 512x512x512", 0) == 0);
  CHECK(text.find(" MWG=64") != std::string::npos);
}

TEST_CASE("malformed clblast tuning files are rejected naming the file", "[clblast_tuning]") {
  const fs::path dir = temp_dir("malformed");
  const std::string head =
      R"({"format": "patchseg-clblast-tuning", "version": 1,
          "device": {"name": "d", "driver_version": "1", "platform": "p"}, )";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not_json", "{ this is not json"},
      {"array", "[1, 2]"},
      {"wrong_format", R"({"format": "other", "version": 1})"},
      {"wrong_version", R"({"format": "patchseg-clblast-tuning", "version": 7})"},
      {"no_device", R"({"format": "patchseg-clblast-tuning", "version": 1, "kernels": []})"},
      {"no_kernels", head + R"("x": 1})"},
      {"unknown_kernel", head + R"("kernels": [{"kernel": "Xfoo", "precision": 32, "parameters": {"A": 1}}]})"},
      {"negative_value", head + R"("kernels": [{"kernel": "Copy", "precision": 32, "parameters": {"COPY_VW": -4}}]})"},
      {"bad_precision", head + R"("kernels": [{"kernel": "Copy", "precision": 31, "parameters": {"COPY_VW": 4}}]})"},
      {"empty_parameters", head + R"("kernels": [{"kernel": "Copy", "precision": 32, "parameters": {}}]})"},
      {"bad_shape", head + R"("kernels": [{"kernel": "Xgemm", "precision": 32,
                                "parameters": {"MWG": 4}, "shape": {"m": 4, "n": 0, "k": 2}}]})"},
  };
  for (const auto& [name, text] : cases) {
    INFO("case " << name);
    const fs::path file = dir / (name + ".json");
    write_text(file, text);
    try {
      patchseg::cl::read_clblast_tuning(file);
      FAIL("accepted a malformed file");
    } catch (const patchseg::InputError& e) {
      CHECK(e.path() == file.string());
      CHECK(std::string(e.what()).find(file.string()) == 0);
    }
  }
  CHECK_THROWS_AS(patchseg::cl::read_clblast_tuning(dir / "missing.json"), patchseg::InputError);
}

TEST_CASE("clblast tuning files are found per device, user folder first", "[clblast_tuning]") {
  CHECK(patchseg::cl::clblast_tuning_file_name("pthread-haswell-AMD EPYC") == "pthread-haswell-AMD_EPYC.json");
  CHECK(patchseg::cl::clblast_tuning_file_name("NVIDIA GeForce RTX 3090 (TM)") == "NVIDIA_GeForce_RTX_3090_TM.json");
  CHECK(patchseg::cl::clblast_tuning_file_name("///") == "device.json");

  const fs::path dir = temp_dir("search");
  const fs::path per_user = temp_dir("search_per_user");
  const std::string name = "Test Device 1";
  using patchseg::cl::ClblastTuningLocations;
  const ClblastTuningLocations both{dir, per_user};
  REQUIRE(patchseg::cl::clblast_tuning_dirs(both) == std::vector<fs::path>{dir / "clblast", per_user / "clblast"});
  CHECK(patchseg::cl::default_clblast_tuning_path(name, both) == dir / "clblast" / "Test_Device_1.json");
  CHECK_FALSE(patchseg::cl::find_clblast_tuning_file(name, both));
  // The per-user store is found when the user folder has no store ...
  write_text(per_user / "clblast" / "Test_Device_1.json", "{}");
  CHECK(patchseg::cl::find_clblast_tuning_file(name, both) == per_user / "clblast" / "Test_Device_1.json");
  // ... and the user folder wins when both have one.
  write_text(dir / "clblast" / "Test_Device_1.json", "{}");
  CHECK(patchseg::cl::find_clblast_tuning_file(name, both) == dir / "clblast" / "Test_Device_1.json");

  // Without a user folder the per-user store is the only one, and where new stores go.
  const ClblastTuningLocations per_user_only{{}, per_user};
  CHECK(patchseg::cl::clblast_tuning_dirs(per_user_only) == std::vector<fs::path>{per_user / "clblast"});
  CHECK(patchseg::cl::default_clblast_tuning_path(name, per_user_only) == per_user / "clblast" / "Test_Device_1.json");
  // Without any folder nothing is found and nowhere to write is an error.
  CHECK(patchseg::cl::clblast_tuning_dirs({}).empty());
  CHECK_FALSE(patchseg::cl::find_clblast_tuning_file(name, {}));
  CHECK_THROWS_AS(patchseg::cl::default_clblast_tuning_path(name, {}), patchseg::Error);
}

TEST_CASE("tuner output is imported: JSON files and cut-off console logs", "[clblast_tuning]") {
  const fs::path dir = temp_dir("import");
  // A finished search space (JSON) whose best is slower than a row of the
  // search space the budget cut off (log only).
  write_text(dir / "xgemm_square" / "clblast_xgemm_1_32.json",
             R"({"kernel_family": "xgemm_1", "precision": "32", "best_kernel": "Xgemm",
                 "best_time": "2.50",
                 "best_parameters": "GEMMK=0 KREG=1 KWG=32 KWI=2 MDIMA=8 MDIMC=8 MWG=64 NDIMB=8 NDIMC=8 NWG=64 PRECISION=32 SA=1 SB=1 STRM=0 STRN=0 VWM=4 VWN=4",
                 "arg_m": "512", "arg_n": "256", "arg_k": "128", "device": "Dev X", "results": []})");
  const std::string esc = "\x1b[32m", end = "\x1b[0m";
  write_text(dir / "xgemm_square" / "tuner.log",
             "* (2/4) Tuning main GEMM kernel\n\n* Options given/available:\n    -m 512 \n"
             "    -n 256 \n    -k 128 \n* Parameters explored: GEMMK MWG NWG KWG MDIMC NDIMC "
             "MDIMA NDIMB KWI VWM VWN STRM STRN SA SB KREG \n"
             "|  ref |     - |   - |       8       8 |  512  256 |   " +
                 esc + "OK" + end + " |  9.0 ms |      - |  " + esc + "reference OK" + end +
                 " |\n"
                 "|    1 |  1887 |    0  128   64   16   16   32   32   32    2    2    2    1    0  "
                 "  0    0    1 |      16      32 |      16      64 |   " +
                 esc + "OK" + end + "    946 ms |      1.95 ms |    0.6 |     " + esc + "results match" + end +
                 " |\n"
                 "|    2 |  1887 |    0   32   32   32   32    8    8   16    2    1    1    1    0  "
                 "  1    0    1 |      32       8 |     128      32 |   " +
                 esc + "OK" + end + "    944 ms |      0.90 ms |    0.3 |     " + esc + "L2 error" + end +
                 " |\n"
                 "|    3 |  1887 |    0   64  128   16    8   32   16   32    2    1    1    0    0  "
                 " 0    1    1 |      8       32 |      16  ");  // cut off mid-row
  write_text(dir / "copy" / "clblast_copy_32.json",
             R"({"kernel_family": "copy", "best_time": "0.10",
                 "best_parameters": "COPY_DIMX=16 COPY_DIMY=8 COPY_VW=4 COPY_WPT=2 PRECISION=32",
                 "device": "Dev X"})");

  const auto rows = patchseg::cl::read_clblast_tuner_log(dir / "xgemm_square" / "tuner.log");
  REQUIRE(rows.size() == 1);  // row 2 did not match the reference, row 3 is cut off
  CHECK(rows[0].kernel == "Xgemm");
  CHECK(rows[0].parameters.at("MWG") == 128);
  CHECK(rows[0].parameters.at("STRM") == 1);
  CHECK(rows[0].time_ms == Approx(1.95));
  CHECK(rows[0].shape == GemmShape{512, 256, 128});

  std::string device;
  const auto entries = patchseg::cl::import_clblast_tuner_runs(dir, &device);
  CHECK(device == "Dev X");
  REQUIRE(entries.size() == 2);
  // Jobs in folder order: copy, xgemm_square.
  CHECK(entries[0].kernel == "Copy");
  CHECK(entries[0].shape.empty());
  CHECK(entries[0].parameters.at("COPY_DIMX") == 16);
  CHECK(entries[0].parameters.count("PRECISION") == 0);
  CHECK(entries[0].precision == clblast::Precision::kSingle);
  CHECK(entries[1].kernel == "Xgemm");
  CHECK(entries[1].time_ms == Approx(1.95));  // the log row beats the JSON best
  CHECK(entries[1].parameters.at("MWG") == 128);
  CHECK(entries[1].shape == GemmShape{512, 256, 128});

  CHECK_THROWS_AS(patchseg::cl::import_clblast_tuner_runs(temp_dir("import_empty")), patchseg::InputError);
}

namespace {

struct GemmProblem {
  std::size_t m, n, k;
  bool trans_a, trans_b;
};

// C = op(A) op(B), row-major, with the device's CLBlast.
std::vector<float> clblast_gemm(patchseg::cl::DeviceContext& context, const GemmProblem& p, const std::vector<float>& a,
                                const std::vector<float>& b) {
  auto buffer = [&](const std::vector<float>& host) {
    return ::cl::Buffer(context.context(), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, host.size() * sizeof(float),
                        const_cast<float*>(host.data()));
  };
  std::vector<float> c(p.m * p.n, -7.0f);
  ::cl::Buffer a_buf = buffer(a), b_buf = buffer(b), c_buf = buffer(c);
  cl_command_queue queue = context.queue()();
  PATCHSEG_CL_CHECK(clblast::Gemm<float>(
      clblast::Layout::kRowMajor, p.trans_a ? clblast::Transpose::kYes : clblast::Transpose::kNo,
      p.trans_b ? clblast::Transpose::kYes : clblast::Transpose::kNo, p.m, p.n, p.k, 1.0f, a_buf(), 0,
      p.trans_a ? p.m : p.k, b_buf(), 0, p.trans_b ? p.k : p.n, 0.0f, c_buf(), 0, p.n, &queue, nullptr));
  PATCHSEG_CL_CHECK(context.queue().enqueueReadBuffer(c_buf, CL_TRUE, 0, c.size() * sizeof(float), c.data()));
  return c;
}

// Checks `c` against the double loop nest within the float error bound.
void require_close_to_reference(const GemmProblem& p, const std::vector<float>& a, const std::vector<float>& b,
                                const std::vector<float>& c) {
  auto a_at = [&](std::size_t i, std::size_t l) { return p.trans_a ? a[l * p.m + i] : a[i * p.k + l]; };
  auto b_at = [&](std::size_t l, std::size_t j) { return p.trans_b ? b[j * p.k + l] : b[l * p.n + j]; };
  std::size_t bad = 0;
  for (std::size_t i = 0; i < p.m; ++i) {    // rows of C
    for (std::size_t j = 0; j < p.n; ++j) {  // columns of C
      double exact = 0.0, magnitude = 0.0;
      for (std::size_t l = 0; l < p.k; ++l) {  // inner dimension
        exact += double(a_at(i, l)) * double(b_at(l, j));
        magnitude += std::abs(double(a_at(i, l)) * double(b_at(l, j)));
      }
      const double bound = kGemmErrorPerTerm * double(p.k) * magnitude;
      if (std::abs(double(c[i * p.n + j]) - exact) > bound) ++bad;
    }
  }
  REQUIRE(bad == 0);
}

}  // namespace

TEST_CASE("GEMM with tuned CLBlast parameters equals the untuned GEMM", "[clblast_tuning][device]") {
  std::optional<patchseg::cl::DeviceContext> context;
  try {
    context.emplace(patchseg::cl::DeviceContext::from_options(patchseg::testing::test_settings().device_options()));
  } catch (const patchseg::DeviceError& e) {
    WARN("no OpenCL device, skipping: " << e.what());
    return;
  }
  const ::cl::Device& device = context->device();
  ClblastTuningStore store;
  store.device_name = device_name_of(device);
  store.driver_version = "test driver";
  store.platform_name = "test";
  // Two Xgemm entries at different shapes (the nearest one is chosen), a
  // direct-kernel entry, and a low switch point so that the larger problems
  // below take the indirect path (with its pad and transpose kernels).
  auto square = test_xgemm({512, 512, 512});
  auto skinny = test_xgemm({64, 4096, 576});
  skinny.parameters["MWG"] = 16;
  skinny.parameters["VWM"] = 1;
  skinny.parameters["MDIMA"] = 8;
  skinny.parameters["MDIMC"] = 8;
  store.kernels = {square, skinny, test_xgemm_direct(), entry("GemmRoutine", {{"XGEMM_MIN_INDIRECT_SIZE", 32}})};
  ClblastTuning tuning(device, store, "test-store.json");
  CHECK_FALSE(tuning.driver_matches());

  std::mt19937 rng(7);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  const std::vector<GemmProblem> problems = {
      {67, 45, 33, false, false},   // primes: padding everywhere
      {96, 80, 72, false, true},    // indirect, B transposed (weight gradient)
      {70, 90, 16, true, false},    // indirect, A transposed (input gradient)
      {16, 24, 8, false, false},    // below the switch point: direct kernel
      {40, 1000, 27, false, false}  // skinny: M small, N large
  };
  for (const auto& p : problems) {
    INFO("m=" << p.m << " n=" << p.n << " k=" << p.k << " trans_a=" << p.trans_a << " trans_b=" << p.trans_b);
    std::vector<float> a(p.m * p.k), b(p.k * p.n);
    for (auto& x : a) x = dist(rng);
    for (auto& x : b) x = dist(rng);
    tuning.reset();
    const auto untuned = clblast_gemm(*context, p, a, b);
    tuning.prepare_gemm({p.m, p.n, p.k});
    // The nearest Xgemm entry is the one CLBlast now uses.
    std::unordered_map<std::string, std::size_t> now;
    REQUIRE(clblast::RetrieveParameters(device(), "Xgemm", clblast::Precision::kSingle, now) ==
            clblast::StatusCode::kSuccess);
    const bool is_skinny = p.m == 40;
    CHECK(now.at("MWG") == (is_skinny ? 16u : 32u));
    REQUIRE(clblast::RetrieveParameters(device(), "GemmRoutine", clblast::Precision::kSingle, now) ==
            clblast::StatusCode::kSuccess);
    CHECK(now.at("XGEMM_MIN_INDIRECT_SIZE") == 32u);
    const auto tuned = clblast_gemm(*context, p, a, b);
    require_close_to_reference(p, a, b, untuned);
    require_close_to_reference(p, a, b, tuned);
  }
  // reset() restores the library's own parameters.
  tuning.reset();
  std::unordered_map<std::string, std::size_t> now;
  REQUIRE(clblast::RetrieveParameters(device(), "GemmRoutine", clblast::Precision::kSingle, now) ==
          clblast::StatusCode::kSuccess);
  CHECK(now.at("XGEMM_MIN_INDIRECT_SIZE") != 32u);

  // An incomplete parameter set is refused with the file and kernel named.
  ClblastTuningStore broken = store;
  broken.kernels = {entry("Xgemm", {{"MWG", 32}})};
  ClblastTuning refused(device, broken, "broken-store.json");
  try {
    refused.apply();
    FAIL("CLBlast accepted an incomplete parameter set");
  } catch (const patchseg::DeviceError& e) {
    CHECK(std::string(e.what()).find("broken-store.json") != std::string::npos);
    CHECK(std::string(e.what()).find("Xgemm") != std::string::npos);
  }
  refused.reset();

  // A store for another device is not applied.
  ClblastTuningStore other = store;
  other.device_name = "another device";
  CHECK_THROWS_AS(ClblastTuning(device, other, "other.json"), patchseg::Error);
}

TEST_CASE("the stored tuning of this device applies and computes correct GEMMs", "[clblast_tuning][device]") {
  std::optional<patchseg::cl::DeviceContext> context;
  try {
    context.emplace(patchseg::cl::DeviceContext::from_options(patchseg::testing::test_settings().device_options()));
  } catch (const patchseg::DeviceError& e) {
    WARN("no OpenCL device, skipping: " << e.what());
    return;
  }
  patchseg::cl::ClblastTuningOptions options;
  options.locations = patchseg::testing::test_settings().tuning;
  auto tuning = ClblastTuning::for_device(context->device(), options);
  if (!tuning) {
    WARN("no CLBlast tuning stored for \"" << device_name_of(context->device()) << "\"");
    return;
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  const GemmProblem p{131, 96, 200, false, true};
  std::vector<float> a(p.m * p.k), b(p.k * p.n);
  for (auto& x : a) x = dist(rng);
  for (auto& x : b) x = dist(rng);
  tuning->prepare_gemm({p.m, p.n, p.k});
  require_close_to_reference(p, a, b, clblast_gemm(*context, p, a, b));
  tuning->reset();
}
