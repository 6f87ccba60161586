#pragma once
// tests/data: $PATCHSEG_TEST_DATA when set (a test program run away from the
// tree it was built in, as scripts/gpu_check.sh runs the bundled ones), else
// the folder the build names (PATCHSEG_TEST_DATA, tests/CMakeLists.txt).

#include <cstdlib>
#include <string>

namespace patchseg::testing {

inline std::string test_data_dir() {
  const char* moved = std::getenv("PATCHSEG_TEST_DATA");
  return moved != nullptr && *moved != '\0' ? std::string(moved) : std::string(PATCHSEG_TEST_DATA);
}

}  // namespace patchseg::testing
