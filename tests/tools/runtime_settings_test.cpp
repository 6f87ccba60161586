#include "tools/runtime_settings.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <string>

#include "host/core/error.hpp"

using patchseg::tools::read_runtime_settings;
using patchseg::tools::RuntimeSettings;

namespace {

// An environment holding exactly `values`.
patchseg::tools::EnvironmentLookup environment(std::map<std::string, std::string> values) {
  return [values = std::move(values)](const std::string& name) -> std::optional<std::string> {
    const auto it = values.find(name);
    if (it == values.end()) return std::nullopt;
    return it->second;
  };
}

// The message read_runtime_settings throws for `values`, "" when it does not throw.
std::string error_of(std::map<std::string, std::string> values) {
  try {
    read_runtime_settings(environment(std::move(values)));
  } catch (const patchseg::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("runtime settings: an empty environment gives every default", "[tools][settings]") {
  const RuntimeSettings s = read_runtime_settings(environment({}));
  CHECK(s.device.empty());
  CHECK(s.icd_vendors.empty());
  CHECK(s.tuning.user_dir.empty());
  CHECK(s.tuning.per_user_dir.empty());
  CHECK(s.gemm_backend == patchseg::nn::GemmBackend::kAuto);
  CHECK(s.conv_algorithm == patchseg::nn::ConvAlgorithm::kAuto);
  CHECK(s.model.empty());
  CHECK(s.openblas_coretype.empty());
  // Empty values count as unset.
  const RuntimeSettings blank = read_runtime_settings(
      environment({{"PATCHSEG_GEMM", ""}, {"PATCHSEG_CONV", ""}, {"PATCHSEG_DEVICE", ""}, {"HOME", ""}}));
  CHECK(blank.gemm_backend == patchseg::nn::GemmBackend::kAuto);
  CHECK(blank.conv_algorithm == patchseg::nn::ConvAlgorithm::kAuto);
  CHECK(blank.tuning.per_user_dir.empty());
}

TEST_CASE("runtime settings: every variable is read", "[tools][settings]") {
  const RuntimeSettings s = read_runtime_settings(environment({
      {"PATCHSEG_DEVICE", "  pthread "},
      {"OCL_ICD_VENDORS", "/opt/vendors"},
      {"PATCHSEG_TUNING_DIR", "/data/tuning"},
      {"HOME", "/home/u"},
      {"PATCHSEG_GEMM", "host"},
      {"PATCHSEG_CONV", "winograd2x2"},
      {"PATCHSEG_MODEL", "/models/m.psm"},
      {"OPENBLAS_CORETYPE", "Haswell"},
  }));
  CHECK(s.device == "pthread");
  CHECK(s.icd_vendors == "/opt/vendors");
  CHECK(s.tuning.user_dir == "/data/tuning");
  CHECK(s.tuning.per_user_dir == "/home/u/.local/share/patchseg/tuning");
  CHECK(s.gemm_backend == patchseg::nn::GemmBackend::kHostBlas);
  CHECK(s.conv_algorithm == patchseg::nn::ConvAlgorithm::kWinograd2x2);
  CHECK(s.model == "/models/m.psm");
  CHECK(s.openblas_coretype == "Haswell");
  // XDG_DATA_HOME, when set, holds the per-user store instead of ~/.local/share.
  const RuntimeSettings xdg = read_runtime_settings(environment({{"HOME", "/home/u"}, {"XDG_DATA_HOME", "/xdg"}}));
  CHECK(xdg.tuning.per_user_dir == "/xdg/patchseg/tuning");
  // The compiler diagnostics' log: in XDG_CACHE_HOME, else ~/.cache.
  CHECK(s.build_log == "/home/u/.cache/patchseg/opencl_build.log");
  CHECK(read_runtime_settings(environment({{"HOME", "/home/u"}, {"XDG_CACHE_HOME", "/c"}})).build_log ==
        "/c/patchseg/opencl_build.log");
  CHECK(read_runtime_settings(environment({})).build_log.empty());
  for (const char* name : {"auto", "clblast", "host"}) {
    CHECK(patchseg::nn::gemm_backend_name(read_runtime_settings(environment({{"PATCHSEG_GEMM", name}})).gemm_backend) ==
          std::string(name));
  }
  for (const char* name : {"auto", "im2col", "winograd", "winograd2x2", "direct"}) {
    CHECK(patchseg::nn::conv_algorithm_name(
              read_runtime_settings(environment({{"PATCHSEG_CONV", name}})).conv_algorithm) == std::string(name));
  }
}

TEST_CASE("runtime settings: an unknown value names the variable and the accepted values", "[tools][settings]") {
  const std::string gemm = error_of({{"PATCHSEG_GEMM", "cublas"}});
  CHECK(gemm.find("PATCHSEG_GEMM=cublas") != std::string::npos);
  CHECK(gemm.find("auto, clblast or host") != std::string::npos);
  const std::string conv = error_of({{"PATCHSEG_CONV", "fft"}});
  CHECK(conv.find("PATCHSEG_CONV=fft") != std::string::npos);
  CHECK(conv.find("im2col") != std::string::npos);
  CHECK(error_of({{"PATCHSEG_GEMM", "Host"}}).find("PATCHSEG_GEMM=Host") != std::string::npos);
}

TEST_CASE("runtime settings: --device wins over PATCHSEG_DEVICE", "[tools][settings]") {
  const RuntimeSettings s =
      read_runtime_settings(environment({{"PATCHSEG_DEVICE", " from-env "}, {"OCL_ICD_VENDORS", "/v"}}));
  CHECK(s.device_options().spec == "from-env");
  CHECK(s.device_options("  ").spec == "from-env");
  CHECK(s.device_options(" 1 ").spec == "1");
  CHECK(s.device_options().icd_vendors == "/v");
  CHECK(read_runtime_settings(environment({})).device_options().spec.empty());
}

TEST_CASE("runtime settings: PATCHSEG_MODEL overrides the bundled model", "[tools][settings]") {
  const RuntimeSettings s = read_runtime_settings(environment({{"PATCHSEG_MODEL", "/elsewhere/m.psm"}}));
  CHECK(patchseg::tools::default_model_path(s) == "/elsewhere/m.psm");
  // This test executable has no share/patchseg/ beside it unless the build put
  // one there: either the bundled model is found there or the error names it.
  try {
    const std::string bundled = patchseg::tools::default_model_path(RuntimeSettings{});
    CHECK(bundled.find("share/patchseg/models/default.psm") != std::string::npos);
  } catch (const patchseg::InputError& e) {
    CHECK(e.path().find("share/patchseg/models/default.psm") != std::string::npos);
    CHECK(std::string(e.what()).find("PATCHSEG_MODEL") != std::string::npos);
  }
}

TEST_CASE("runtime settings: an mpirun launch gives the rank, size and local rank", "[tools][settings][mpi]") {
  CHECK_FALSE(read_runtime_settings(environment({})).mpi.launched());
  const RuntimeSettings s = read_runtime_settings(
      environment({{"OMPI_COMM_WORLD_SIZE", "4"}, {"OMPI_COMM_WORLD_RANK", "3"}, {"OMPI_COMM_WORLD_LOCAL_RANK", "1"}}));
  CHECK(s.mpi.launched());
  CHECK(s.mpi.size == 4);
  CHECK(s.mpi.rank == 3);
  CHECK(s.mpi.local_rank == 1);
  CHECK(error_of({{"OMPI_COMM_WORLD_SIZE", "two"}}).find("OMPI_COMM_WORLD_SIZE=two") != std::string::npos);
  CHECK(error_of({{"OMPI_COMM_WORLD_SIZE", "0"}}).find("at least 1") != std::string::npos);
  CHECK(error_of({{"OMPI_COMM_WORLD_SIZE", "2"}, {"OMPI_COMM_WORLD_RANK", "2"}}).find("not below") !=
        std::string::npos);
}

TEST_CASE("runtime settings: --gemm, --conv and --device-path win over their variables", "[tools][settings]") {
  RuntimeSettings s = read_runtime_settings(
      environment({{"PATCHSEG_GEMM", "host"}, {"PATCHSEG_CONV", "direct"}, {"PATCHSEG_DEVICE_PATH", "gpu"}}));
  CHECK(s.device_path == patchseg::nn::DevicePath::kGpu);
  CHECK(read_runtime_settings(environment({})).device_path == patchseg::nn::DevicePath::kAuto);
  set_kernel_choice(s, "--gemm", "clblast");
  set_kernel_choice(s, "--conv", "winograd");
  set_kernel_choice(s, "--device-path", "auto");
  CHECK(s.gemm_backend == patchseg::nn::GemmBackend::kClblast);
  CHECK(s.conv_algorithm == patchseg::nn::ConvAlgorithm::kWinograd);
  CHECK(s.device_path == patchseg::nn::DevicePath::kAuto);
  CHECK_THROWS_WITH(set_kernel_choice(s, "--device-path", "cpu"),
                    Catch::Contains("--device-path cpu: unknown device path 'cpu' (expected auto or gpu)"));
  CHECK_THROWS_AS(set_kernel_choice(s, "--gemm", "cublas"), patchseg::UsageError);
  CHECK(error_of({{"PATCHSEG_DEVICE_PATH", "cpu"}}).find("PATCHSEG_DEVICE_PATH=cpu") != std::string::npos);
  // Every choice is an option named for its variable.
  for (const patchseg::tools::KernelChoice& choice : patchseg::tools::kKernelChoices)
    CHECK_NOTHROW(set_kernel_choice(s, choice.option, "auto"));
}
