// The main of every test executable: an entry point like patchseg's, it reads
// the environment once (PATCHSEG_DEVICE, PATCHSEG_GEMM, PATCHSEG_CONV,
// OPENBLAS_CORETYPE, ...; tools/runtime_settings.hpp) and applies it before
// Catch2 runs the tests.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <exception>
#include <iostream>

#include "tests/support/test_settings.hpp"

int main(int argc, char** argv) {
  try {
    patchseg::tools::apply_runtime_settings(patchseg::testing::test_settings());
  } catch (const std::exception& e) {
    std::cerr << "test settings: " << e.what() << "\n";
    return 2;
  }
  return Catch::Session().run(argc, argv);
}
