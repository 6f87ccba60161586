#pragma once
// What the OpenCL compiler says while it builds a program, kept out of the
// terminal. PoCL compiles with clang inside clBuildProgram: the warnings go to
// the program's build log (CL_PROGRAM_BUILD_LOG), while clang's summary
// ("34 warnings generated.") is written straight to the process's stderr,
// file descriptor 2. build_with_diagnostics points descriptor 2 at a
// temporary file for the length of the build and appends both texts to the
// log file; they reach the terminal only when echo is on (patchseg
// --verbose) or when the log cannot be written.

#include <CL/opencl.hpp>

#include <functional>
#include <string>

namespace patchseg::cl {

struct BuildDiagnosticsOptions {
  // File the diagnostics of every build that printed any are appended to,
  // its folder made when missing (patchseg: $XDG_CACHE_HOME/patchseg/
  // opencl_build.log, else ~/.cache/patchseg/opencl_build.log); empty: none kept.
  // A process that finds it above kMaxBuildLogBytes starts it afresh.
  std::string log_path;
  bool echo = false;  // also print them to stderr
};

inline constexpr std::size_t kMaxBuildLogBytes = std::size_t{1} << 20;

// Process-wide; set once at start by the entry point.
void set_build_diagnostics(BuildDiagnosticsOptions options);
BuildDiagnosticsOptions build_diagnostics();

// Runs `build` (a clBuildProgram of `program` for `device`) with stderr
// captured, then records what it printed and the program's build log under a
// header naming `label`, the device and the options. Builds are serialized
// while descriptor 2 is redirected: what another thread writes to stderr in
// that window lands in the log too. Returns the build log.
std::string build_with_diagnostics(const ::cl::Program& program, const ::cl::Device& device, const std::string& options,
                                   const std::string& label, const std::function<void()>& build);

}  // namespace patchseg::cl
