// The main of every test executable: an entry point like patchseg's, it reads
// the environment once (PATCHSEG_DEVICE, PATCHSEG_GEMM, PATCHSEG_CONV,
// PATCHSEG_DEVICE_PATH, OPENBLAS_CORETYPE, ...; tools/runtime_settings.hpp),
// lets --gemm, --conv and --device-path override their variables (`test_nn
// --device-path gpu` runs the GPU path's kernels on any device), and applies
// the settings before Catch2 runs the tests.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "tests/support/test_settings.hpp"

int main(int argc, char** argv) {
  Catch::Session session;
  std::vector<std::string> values(std::size(patchseg::tools::kKernelChoices));
  auto cli = session.cli();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const patchseg::tools::KernelChoice& choice = patchseg::tools::kKernelChoices[i];
    cli |= Catch::clara::Opt(values[i], "name")[choice.option](choice.help);
  }
  session.cli(cli);
  if (const int status = session.applyCommandLine(argc, argv); status != 0) return status;
  try {
    patchseg::tools::RuntimeSettings& settings = patchseg::testing::test_settings();
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!values[i].empty())
        patchseg::tools::set_kernel_choice(settings, patchseg::tools::kKernelChoices[i].option, values[i]);
    }
    patchseg::tools::apply_runtime_settings(settings);
  } catch (const std::exception& e) {
    std::cerr << "test settings: " << e.what() << "\n";
    return 2;
  }
  return session.run();
}
