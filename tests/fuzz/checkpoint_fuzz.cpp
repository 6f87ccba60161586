// Fuzzes read_checkpoint, then the host-side half of restore_checkpoint: the
// architecture comparison with a default model's options, and validate() as
// building a model from the checkpoint's options would. Restoring itself
// uploads to an OpenCL device and is not fuzzed. Each input runs twice: as
// given, and with the preamble's checksum recomputed so that the header and
// tensor directory checks are reached.

#include "nn/checkpoint.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

void read(const std::uint8_t* data, std::size_t size) {
  using namespace patchseg;
  const std::string path = fuzz::write_input_file("checkpoint.psm", data, size);
  fuzz::expect_clean([&] {
    const nn::Checkpoint checkpoint = nn::read_checkpoint(path);
    nn::architecture_differences(checkpoint.model, nn::NetworkOptions{});
    nn::validate(checkpoint.model);
    nn::describe(checkpoint.model);
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  read(data, size);
  const std::string sealed = patchseg::fuzz::with_fnv1a_preamble_checksum(data, size);
  if (!sealed.empty()) read(reinterpret_cast<const std::uint8_t*>(sealed.data()), sealed.size());
  return 0;
}
