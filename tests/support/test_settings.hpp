#pragma once
// The environment's settings of a test executable, read once
// (tools/runtime_settings.hpp); tests/catch_main.cpp applies them.

#include "tools/runtime_settings.hpp"

namespace patchseg::testing {

inline const tools::RuntimeSettings& test_settings() {
  static const tools::RuntimeSettings settings = tools::read_runtime_settings();
  return settings;
}

}  // namespace patchseg::testing
