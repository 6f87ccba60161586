#pragma once
// Writes triangle meshes, optionally with per-vertex colours and per-vertex
// and per-face labels, atomically.

#include <array>
#include <cstdint>
#include <string>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

struct MeshAttributes {
  VertexData<std::array<std::uint8_t, 3>> vertex_colors;  // empty or #V
  FaceData<std::array<std::uint8_t, 3>> face_colors;      // empty or #F
  VertexData<int> vertex_labels;                          // empty or #V, written as property "label"
  FaceData<int> face_labels;                              // empty or #F, written as property "label"
  VertexData<float> vertex_confidence;                    // empty or #V, property "confidence"
};

// The format follows the extension: .ply (ASCII, with every attribute given),
// .obj or .off (geometry only). Throws patchseg::Error on an attribute of the
// wrong size or an unknown extension, InputError when the file cannot be written.
void write_mesh(const std::string& path, const TriangleMesh& mesh, const MeshAttributes& attributes = {});

}  // namespace patchseg
