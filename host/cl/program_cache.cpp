#include "host/cl/program_cache.hpp"

#include "host/cl/build_diagnostics.hpp"
#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "host/core/fnv1a.hpp"

namespace patchseg::cl {

std::uint64_t source_hash(const std::string& text) { return fnv1a64(text.data(), text.size()); }

::cl::Program build_program(const ::cl::Context& context, const ::cl::Device& device, const std::string& source,
                            const std::string& options, const std::string& label) {
  ::cl::Program program = PATCHSEG_CL_CHECK(::cl::Program(context, source));
  cl_int status = CL_SUCCESS;
  std::string log = build_with_diagnostics(program, device, options, label, [&] {
    try {
      status = program.build(std::vector<::cl::Device>{device}, options.c_str());
    } catch (const ::cl::BuildError& e) {
      status = e.err();
    } catch (const ::cl::Error& e) {
      status = e.err();
    }
  });
  if (status != CL_SUCCESS) {
    if (log.empty()) log = "(no build log available)";
    std::string device_name;
    try {
      device_name = device.getInfo<CL_DEVICE_NAME>();
    } catch (const ::cl::Error&) {
      device_name = "(unknown device)";
    }
    throw DeviceError("building OpenCL program " + label + " for device \"" + device_name + "\" with options \"" +
                      options + "\" failed: " + cl_error_name(status) + " (" + std::to_string(status) +
                      ")\nbuild log:\n" + log);
  }
  return program;
}

ProgramCache& ProgramCache::instance() {
  static ProgramCache cache;
  return cache;
}

::cl::Program ProgramCache::get(const ::cl::Context& context, const ::cl::Device& device, const std::string& source,
                                const std::string& options, const std::string& label) {
  const std::string full_options =
      options.empty() ? std::string(kDefaultBuildOptions) : std::string(kDefaultBuildOptions) + " " + options;
  Key key{context(), device(), source_hash(source), full_options};
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = programs_.find(key);
  if (it != programs_.end()) return it->second;
  ::cl::Program program = build_program(context, device, source, full_options, label);
  ++builds_;
  programs_.emplace(std::move(key), program);
  return program;
}

std::size_t ProgramCache::builds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return builds_;
}

std::size_t ProgramCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return programs_.size();
}

}  // namespace patchseg::cl
