#include "host/mesh/mesh_reader.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <new>
#include <vector>

#include "host/core/error.hpp"
#include "host/core/message_text.hpp"
#include "host/mesh/mesh_parsers.hpp"

namespace patchseg {
namespace {

namespace om = OpenMesh;

// Collects OpenMesh's parsed vertices and faces without building a halfedge
// structure, which would silently drop non-manifold faces and so hide them
// from validation. Attributes the pipeline does not use are ignored.
class SoupImporter final : public om::IO::BaseImporter {
 public:
  explicit SoupImporter(PolygonSoup& soup) : soup_(soup) {}

  om::VertexHandle add_vertex(const om::Vec3f& p) override { return add_vertex(om::Vec3d(p)); }
  om::VertexHandle add_vertex(const om::Vec3d& p) override {
    soup_.points.emplace_back(p[0], p[1], p[2]);
    return om::VertexHandle(static_cast<int>(soup_.points.size()) - 1);
  }
  om::VertexHandle add_vertex() override { return add_vertex(om::Vec3d(0, 0, 0)); }
  om::FaceHandle add_face(const VHandles& indices) override {
    std::vector<int> polygon;
    polygon.reserve(indices.size());
    for (const auto& handle : indices) polygon.push_back(handle.idx());
    soup_.polygons.push_back(std::move(polygon));
    return om::FaceHandle(static_cast<int>(soup_.polygons.size()) - 1);
  }
  void set_point(om::VertexHandle v, const om::Vec3f& p) override {
    if (v.idx() >= 0 && static_cast<std::size_t>(v.idx()) < soup_.points.size())
      soup_.points[v.idx()] = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  std::size_t n_vertices() const override { return soup_.points.size(); }
  std::size_t n_faces() const override { return soup_.polygons.size(); }
  std::size_t n_edges() const override { return 0; }

  // Connectivity given as halfedges (OpenMesh's own binary format) is not supported.
  om::HalfedgeHandle add_edge(om::VertexHandle, om::VertexHandle) override { return om::HalfedgeHandle(); }
  om::FaceHandle add_face(om::HalfedgeHandle) override { return om::FaceHandle(); }
  void set_halfedge(om::VertexHandle, om::HalfedgeHandle) override {}
  void set_next(om::HalfedgeHandle, om::HalfedgeHandle) override {}
  void set_face(om::HalfedgeHandle, om::FaceHandle) override {}

  void add_face_texcoords(om::FaceHandle, om::VertexHandle, const std::vector<om::Vec2f>&) override {}
  void add_face_texcoords(om::FaceHandle, om::VertexHandle, const std::vector<om::Vec3f>&) override {}
  void set_face_texindex(om::FaceHandle, int) override {}
  void set_normal(om::VertexHandle, const om::Vec3f&) override {}
  void set_normal(om::VertexHandle, const om::Vec3d&) override {}
  void set_color(om::VertexHandle, const om::Vec3uc&) override {}
  void set_color(om::VertexHandle, const om::Vec4uc&) override {}
  void set_color(om::VertexHandle, const om::Vec3f&) override {}
  void set_color(om::VertexHandle, const om::Vec4f&) override {}
  void set_texcoord(om::VertexHandle, const om::Vec2f&) override {}
  void set_status(om::VertexHandle, const om::Attributes::StatusInfo&) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(om::HalfedgeHandle, const om::Vec2f&) override {}
  void set_texcoord(om::VertexHandle, const om::Vec3f&) override {}
  void set_texcoord(om::HalfedgeHandle, const om::Vec3f&) override {}
  void set_status(om::HalfedgeHandle, const om::Attributes::StatusInfo&) override {}
  void set_color(om::EdgeHandle, const om::Vec3uc&) override {}
  void set_color(om::EdgeHandle, const om::Vec4uc&) override {}
  void set_color(om::EdgeHandle, const om::Vec3f&) override {}
  void set_color(om::EdgeHandle, const om::Vec4f&) override {}
  void set_status(om::EdgeHandle, const om::Attributes::StatusInfo&) override {}
  void set_normal(om::FaceHandle, const om::Vec3f&) override {}
  void set_normal(om::FaceHandle, const om::Vec3d&) override {}
  void set_color(om::FaceHandle, const om::Vec3uc&) override {}
  void set_color(om::FaceHandle, const om::Vec4uc&) override {}
  void set_color(om::FaceHandle, const om::Vec3f&) override {}
  void set_color(om::FaceHandle, const om::Vec4f&) override {}
  void set_status(om::FaceHandle, const om::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  PolygonSoup& soup_;
};

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// OpenMesh's STL reader loops over the declared triangle count of a binary
// file; check it against the file's size first so that a hostile header
// cannot exhaust memory.
void check_binary_stl_size(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string start(5, '\0');
  in.read(start.data(), 5);
  if (start == "solid") return;  // ASCII: facets are read until endsolid.
  if (size < 84) throw InputError(path, "too short for a binary STL file");
  std::uint32_t triangles = 0;
  in.seekg(80);
  in.read(reinterpret_cast<char*>(&triangles), 4);
  if (84 + 50ull * triangles != size)
    throw InputError(path, "binary STL declares " + std::to_string(triangles) + " triangles but holds " +
                               std::to_string(size) + " bytes");
}

// The file, checked to exist with a mesh extension, through its format's reader.
PolygonSoup read_checked_file(const std::string& path, const std::string& ext, std::uintmax_t size) {
  if (ext == ".obj" || ext == ".off") {
    std::ifstream in(path);
    return ext == ".obj" ? parse_obj(in, path) : parse_off(in, path, size);
  }
  if (ext == ".ply") {
    std::ifstream in(path, std::ios::binary);
    return parse_ply(in, path, size);
  }
  check_binary_stl_size(path, size);
  PolygonSoup soup;
  SoupImporter importer(soup);
  om::IO::Options options;
  // OpenMesh's IO manager and its readers are process-wide singletons, and
  // meshes may be read on several threads at once (preprocess).
  static std::mutex openmesh_io;
  const std::lock_guard lock(openmesh_io);
  if (!om::IO::IOManager().read(path, importer, options))
    throw InputError(path, "cannot parse it as " + lowercase_extension(path).substr(1) + " (malformed file)");
  return soup;
}

}  // namespace

bool is_mesh_file(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
}

PolygonSoup read_polygon_soup(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a mesh file");
  if (!is_mesh_file(path))
    throw InputError(
        path, "unknown mesh format '" + printable(lowercase_extension(path)) + "' (supported: .obj .off .ply .stl)");
  if (!std::ifstream(path)) throw InputError(path, "cannot open the file for reading");
  if (std::filesystem::file_size(path, ec) == 0) throw InputError(path, "the file is empty");

  const std::string ext = lowercase_extension(path);
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  try {
    return read_checked_file(path, ext, size);
  } catch (const std::bad_alloc&) {
    throw InputError(path, "not enough memory to read a mesh file of " + byte_size_text(static_cast<double>(size)));
  }
}

}  // namespace patchseg
