#pragma once
// The --device option shared by every command that runs OpenCL code: an index
// or a name substring (see host/cl/device_selection.hpp); when absent the
// PATCHSEG_DEVICE environment variable, then the first GPU, then the first CPU.

#include <CLI/CLI.hpp>

#include <string>

namespace patchseg::tools {

inline CLI::Option* add_device_option(CLI::App& command, std::string& spec) {
  return command.add_option("--device", spec,
                            "OpenCL device: index or name substring (default: $PATCHSEG_DEVICE, else first GPU, "
                            "else first CPU; `patchseg devices` lists them)");
}

}  // namespace patchseg::tools
