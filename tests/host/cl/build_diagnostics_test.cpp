// The OpenCL compiler's diagnostics go to the build log file, not to stderr
// (unless echoed): a kernel with a warning is built with descriptor 2 pointed
// at a file by the test itself, which must stay free of it.
#include "host/cl/build_diagnostics.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/cl/program_cache.hpp"
#include "tests/support/cl_test_device.hpp"

namespace {

namespace fs = std::filesystem;

std::string text_of_file(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// What a build of a kernel with one warning writes to descriptor 2. The
// kernel's code holds the time (PoCL's binary cache hashes the preprocessed
// source), so the compiler runs every time.
std::string stderr_of_build_with_warning() {
  auto& ctx = patchseg::testing::cl_test_device();
  const std::string source =
      "__kernel void diagnostics_probe(__global float* y) { int truncated = 1.5; y[0] = truncated; y[1] = " +
      std::to_string(std::chrono::steady_clock::now().time_since_epoch().count() % 16777216) + "; }\n";
  std::FILE* sink = std::tmpfile();
  REQUIRE(sink != nullptr);
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  ::dup2(::fileno(sink), STDERR_FILENO);
  patchseg::cl::build_program(ctx.context(), ctx.device(), source, patchseg::cl::kDefaultBuildOptions,
                              "diagnostics_probe.cl");
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::string text;
  std::rewind(sink);
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, sink)) > 0;) text.append(buffer, n);
  std::fclose(sink);
  return text;
}

}  // namespace

TEST_CASE("the compiler's diagnostics go to the build log, on stderr only when echoed", "[cl]") {
  const patchseg::cl::BuildDiagnosticsOptions before = patchseg::cl::build_diagnostics();
  const fs::path log = fs::temp_directory_path() / "patchseg_build_diagnostics_test" / "build.log";
  fs::remove_all(log.parent_path());
  patchseg::cl::set_build_diagnostics({log.string(), false});
  const std::string quiet = stderr_of_build_with_warning();
  CHECK(quiet.find("generated") == std::string::npos);
  CHECK(quiet.find("diagnostics_probe") == std::string::npos);
  const std::string logged = text_of_file(log);
  // Every driver logs the build; PoCL's clang gives the warning and its summary line.
  const bool pocl = patchseg::testing::cl_test_device().info().platform_name.find("Portable") != std::string::npos;
  if (pocl) {
    CHECK(logged.find("diagnostics_probe.cl") != std::string::npos);
    CHECK(logged.find("implicit conversion") != std::string::npos);
    CHECK(logged.find("1 warning generated.") != std::string::npos);
  }
  patchseg::cl::set_build_diagnostics({log.string(), true});
  const std::string echoed = stderr_of_build_with_warning();
  if (pocl) CHECK(echoed.find("1 warning generated.") != std::string::npos);
  patchseg::cl::set_build_diagnostics(before);
  fs::remove_all(log.parent_path());
}
