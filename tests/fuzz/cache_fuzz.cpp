// Fuzzes read_cache_entry, then reads the entry's preprocess fingerprint as
// training does (mesh_input_options_from_fingerprint). Each input runs twice:
// as given, and with the preamble's checksum recomputed so that the header
// and payload checks are reached.

#include "pipeline/preprocess_cache.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

void read_entry(const std::uint8_t* data, std::size_t size) {
  using namespace patchseg;
  const std::string path = fuzz::write_input_file("entry.psc", data, size);
  fuzz::expect_clean([&] {
    const pipeline::CacheEntry entry = pipeline::read_cache_entry(path);
    pipeline::mesh_input_options_from_fingerprint(entry.fingerprint);
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  read_entry(data, size);
  const std::string sealed = patchseg::fuzz::with_fnv1a_preamble_checksum(data, size);
  if (!sealed.empty()) read_entry(reinterpret_cast<const std::uint8_t*>(sealed.data()), sealed.size());
  return 0;
}
