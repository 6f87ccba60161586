#pragma once
// Strict parsers for the formats whose OpenMesh readers are lax: OpenMesh's
// OBJ reader skips vertex lines it cannot parse (shifting every later index)
// and drops faces it dislikes, its OFF reader trusts the header's counts (a
// huge count exhausts memory), and its PLY reader trusts every count and list
// length and loops forever on headers it does not understand. These parsers
// keep every face as written and report problems with the file's line number
// or the element and row.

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

// PLY, ASCII or binary of either byte order: the x, y, z properties of the
// vertex element and the vertex_indices (or vertex_index) list of the face
// element; other elements and properties are read past. The header must
// follow the PLY grammar; element counts and list lengths are checked against
// the file's size before anything is allocated. `in` must be opened binary.
PolygonSoup parse_ply(std::istream& in, const std::string& path, std::uintmax_t file_size);

}  // namespace patchseg
