#pragma once
// Each subcommand adds itself to the application; the callback it sets runs
// the command and throws patchseg errors, which main maps to exit codes.

#include <CLI/CLI.hpp>

namespace patchseg::tools {

void add_info_command(CLI::App& app);

}  // namespace patchseg::tools
