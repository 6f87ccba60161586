#pragma once
// Built OpenCL programs, kept for the life of the process and keyed by
// (context, device, 64-bit FNV-1a hash of the source, build options), so a
// kernel file is compiled once per device and option set however many layers
// use it. Thread-safe. PoCL additionally keeps compiled binaries on disk in
// POCL_CACHE_DIR, which makes the first build of a later process cheap.

#include <CL/opencl.hpp>

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

namespace patchseg::cl {

// Options every build starts with: OpenCL C 1.2 and strict IEEE math (never
// -cl-fast-relaxed-math, -cl-mad-enable or -cl-unsafe-math-optimizations), so
// results match the host references. Kernel files that need exact agreement
// also disable contraction with `#pragma OPENCL FP_CONTRACT OFF`.
inline constexpr const char* kDefaultBuildOptions = "-cl-std=CL1.2";

// 64-bit FNV-1a of a string.
std::uint64_t source_hash(const std::string& text);

// Builds `source` for one device, the compiler's diagnostics kept in the build
// log file (host/cl/build_diagnostics.hpp); throws DeviceError carrying the
// device name, the options and the full build log when compilation fails.
// `label` names the source in messages (its kernel file path).
::cl::Program build_program(const ::cl::Context& context, const ::cl::Device& device, const std::string& source,
                            const std::string& options, const std::string& label);

class ProgramCache {
 public:
  // The process-wide cache.
  static ProgramCache& instance();

  // The program built from `source` with kDefaultBuildOptions + " " + options,
  // building it on first use.
  ::cl::Program get(const ::cl::Context& context, const ::cl::Device& device, const std::string& source,
                    const std::string& options, const std::string& label);

  // Number of programs built so far (cache misses).
  std::size_t builds() const;
  std::size_t size() const;

 private:
  using Key = std::tuple<cl_context, cl_device_id, std::uint64_t, std::string>;
  mutable std::mutex mutex_;
  std::map<Key, ::cl::Program> programs_;
  std::size_t builds_ = 0;
};

}  // namespace patchseg::cl
