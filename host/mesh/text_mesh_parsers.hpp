#pragma once
// Strict parsers for the two text formats whose OpenMesh readers are lax:
// OpenMesh's OBJ reader skips vertex lines it cannot parse (shifting every
// later index) and drops faces it dislikes, and its OFF reader trusts the
// header's counts (a huge count exhausts memory). These parsers keep every
// face as written and report problems with the file's line number.

#include <cstdint>
#include <istream>
#include <string>

#include "host/mesh/mesh_reader.hpp"

namespace patchseg {

// Wavefront OBJ: v and f records (f may use v/vt/vn and negative indices);
// other records are ignored. Throws InputError naming `path` and the line.
PolygonSoup parse_obj(std::istream& in, const std::string& path);

// ASCII OFF (also COFF, NOFF, ...: per-vertex extras are ignored). Counts are
// checked against the file's size before anything is allocated.
PolygonSoup parse_off(std::istream& in, const std::string& path, std::uintmax_t file_size);

}  // namespace patchseg
