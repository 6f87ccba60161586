#pragma once
// The kernel choices (--gemm, --conv, --device-path; tools/runtime_settings.hpp)
// as options of a CLI11 program: each, when given, overrides its environment
// variable in `settings` and is applied at once (before any command runs).

#include <CLI/CLI.hpp>

#include <string>

#include "host/core/error.hpp"
#include "tools/runtime_settings.hpp"

namespace patchseg::tools {

inline void add_kernel_choice_options(CLI::App& app, RuntimeSettings& settings) {
  for (const KernelChoice& choice : kKernelChoices) {
    const std::string option = choice.option;
    app.add_option_function<std::string>(
        option,
        [&settings, option](const std::string& value) {
          try {
            set_kernel_choice(settings, option, value);
          } catch (const UsageError& e) {
            throw CLI::ValidationError(e.what());  // reported as CLI11 reports a bad value
          }
          apply_kernel_choices(settings);
        },
        std::string(choice.help) + " (default: $" + choice.variable + ", else auto)");
  }
}

}  // namespace patchseg::tools
