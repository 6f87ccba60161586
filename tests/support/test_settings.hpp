#pragma once
// The environment's settings of a test executable, read once
// (tools/runtime_settings.hpp); tests/catch_main.cpp applies them, after its
// --gemm, --conv and --device-path options have overridden theirs.

#include "tools/runtime_settings.hpp"

namespace patchseg::testing {

inline tools::RuntimeSettings& test_settings() {
  static tools::RuntimeSettings settings = tools::read_runtime_settings();
  return settings;
}

}  // namespace patchseg::testing
