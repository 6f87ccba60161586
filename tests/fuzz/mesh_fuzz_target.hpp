#pragma once
// The body of the OBJ, OFF, PLY and STL targets: what `patchseg info` does
// with a file (tools/commands/info_command.cpp): read and validate it into a
// working triangle mesh, then compute its statistics.

#include "host/mesh/mesh_stats.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace patchseg::fuzz {

// `extension` with its dot: ".obj", ".off", ".ply", ".stl".
inline void fuzz_mesh_file(const std::string& extension, const std::uint8_t* data, std::size_t size) {
  const std::string path = write_input_file("input" + extension, data, size);
  expect_clean([&] {
    const ValidatedMesh mesh = load_mesh(path);
    compute_mesh_stats(mesh);
  });
}

}  // namespace patchseg::fuzz
