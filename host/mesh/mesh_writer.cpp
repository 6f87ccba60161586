#include "host/mesh/mesh_writer.hpp"

#include <filesystem>
#include <iomanip>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"

namespace patchseg {
namespace {

template <typename Data>
void check_size(const Data& data, int expected, const char* what) {
  if (!data.empty() && static_cast<int>(data.size()) != expected)
    throw Error(std::string("writing a mesh: ") + what + " has " + std::to_string(data.size()) + " entries, expected " +
                std::to_string(expected));
}

void write_ply(std::ostream& out, const TriangleMesh& mesh, const MeshAttributes& a) {
  out << "ply\nformat ascii 1.0\ncomment written by patchseg\n";
  out << "element vertex " << mesh.num_vertices() << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (!a.vertex_colors.empty()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!a.vertex_labels.empty()) out << "property int label\n";
  if (!a.vertex_confidence.empty()) out << "property float confidence\n";
  out << "element face " << mesh.num_faces() << "\nproperty list uchar int vertex_indices\n";
  if (!a.face_colors.empty()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!a.face_labels.empty()) out << "property int label\n";
  out << "end_header\n" << std::setprecision(17);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    out << mesh.vertices(v, 0) << ' ' << mesh.vertices(v, 1) << ' ' << mesh.vertices(v, 2);
    if (!a.vertex_colors.empty())
      for (int k = 0; k < 3; ++k) out << ' ' << int(a.vertex_colors[v][k]);
    if (!a.vertex_labels.empty()) out << ' ' << a.vertex_labels[v];
    if (!a.vertex_confidence.empty())
      out << ' ' << std::setprecision(6) << a.vertex_confidence[v] << std::setprecision(17);
    out << '\n';
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out << "3 " << mesh.faces(f, 0) << ' ' << mesh.faces(f, 1) << ' ' << mesh.faces(f, 2);
    if (!a.face_colors.empty())
      for (int k = 0; k < 3; ++k) out << ' ' << int(a.face_colors[f][k]);
    if (!a.face_labels.empty()) out << ' ' << a.face_labels[f];
    out << '\n';
  }
}

void write_obj(std::ostream& out, const TriangleMesh& mesh) {
  out << std::setprecision(17);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    out << "v " << mesh.vertices(v, 0) << ' ' << mesh.vertices(v, 1) << ' ' << mesh.vertices(v, 2) << '\n';
  for (int f = 0; f < mesh.num_faces(); ++f)
    out << "f " << mesh.faces(f, 0) + 1 << ' ' << mesh.faces(f, 1) + 1 << ' ' << mesh.faces(f, 2) + 1 << '\n';
}

void write_off(std::ostream& out, const TriangleMesh& mesh) {
  out << "OFF\n" << mesh.num_vertices() << ' ' << mesh.num_faces() << " 0\n" << std::setprecision(17);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    out << mesh.vertices(v, 0) << ' ' << mesh.vertices(v, 1) << ' ' << mesh.vertices(v, 2) << '\n';
  for (int f = 0; f < mesh.num_faces(); ++f)
    out << "3 " << mesh.faces(f, 0) << ' ' << mesh.faces(f, 1) << ' ' << mesh.faces(f, 2) << '\n';
}

}  // namespace

void write_mesh(const std::string& path, const TriangleMesh& mesh, const MeshAttributes& attributes) {
  check_size(attributes.vertex_colors, mesh.num_vertices(), "vertex_colors");
  check_size(attributes.vertex_labels, mesh.num_vertices(), "vertex_labels");
  check_size(attributes.vertex_confidence, mesh.num_vertices(), "vertex_confidence");
  check_size(attributes.face_colors, mesh.num_faces(), "face_colors");
  check_size(attributes.face_labels, mesh.num_faces(), "face_labels");
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".ply" && ext != ".obj" && ext != ".off")
    throw Error("writing a mesh: cannot write '" + ext + "' files (use .ply, .obj or .off): " + path);
  write_file_atomically(path, [&](std::ostream& out) {
    if (ext == ".ply")
      write_ply(out, mesh, attributes);
    else if (ext == ".obj")
      write_obj(out, mesh);
    else
      write_off(out, mesh);
  });
}

}  // namespace patchseg
