// Fuzzes the PLY reader: read_polygon_soup, validate_mesh, compute_mesh_stats.

#include "tests/fuzz/mesh_fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  patchseg::fuzz::fuzz_mesh_file(".ply", data, size);
  return 0;
}
