#include "host/mesh/mesh_reader.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "host/core/error.hpp"
#include "host/mesh/text_mesh_parsers.hpp"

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

// The scalar types of the PLY format, by their old and their sized names,
// and their bytes in a binary file; 0 for an unknown type.
std::size_t ply_type_bytes(const std::string& type) {
  static const std::map<std::string, std::size_t> kBytes = {
      {"char", 1},  {"uchar", 1},  {"int8", 1},  {"uint8", 1},   {"short", 2},   {"ushort", 2},
      {"int16", 2}, {"uint16", 2}, {"int", 4},   {"uint", 4},    {"int32", 4},   {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = kBytes.find(type);
  return it == kBytes.end() ? 0 : it->second;
}

bool is_ply_float_type(const std::string& type) {
  return type == "float" || type == "float32" || type == "double" || type == "float64";
}

bool is_ply_signed_type(const std::string& type) {
  return type == "char" || type == "int8" || type == "short" || type == "int16" || type == "int" || type == "int32";
}

struct PlyProperty {
  std::string type;
  std::string length_type;  // the type of a list's length; empty for a scalar
};

struct PlyElement {
  std::string name;
  std::uintmax_t count = 0;
  std::vector<PlyProperty> properties;
};

// Reads one value of `type` from a PLY body as OpenMesh does (ASCII values
// by stream extraction, so "1-7" is 1 then -7); `value` is the value of an
// integer type. False at the end of the file; throws InputError naming the
// element and row on an ASCII value that does not read as its type.
bool read_ply_value(std::istream& in, const std::string& type, bool ascii, bool big_endian, long long& value,
                    const std::string& path, const PlyElement& element, std::uintmax_t row) {
  if (ascii) {
    bool read = false;
    if (type == "double" || type == "float64") {
      double number = 0;
      read = static_cast<bool>(in >> number);
    } else if (is_ply_float_type(type)) {
      float number = 0;
      read = static_cast<bool>(in >> number);
    } else {
      read = static_cast<bool>(in >> value);
    }
    if (read) return true;
    if (in.eof()) return false;
    throw InputError(path, element.name + " " + std::to_string(row) + ": a value that is not a PLY " + type);
  }
  const std::size_t bytes = ply_type_bytes(type);
  unsigned char raw[8] = {};
  if (!in.read(reinterpret_cast<char*>(raw), static_cast<std::streamsize>(bytes))) return false;
  if (big_endian) std::reverse(raw, raw + bytes);
  unsigned long long bits = 0;
  for (std::size_t k = bytes; k-- > 0;) bits = bits << 8 | raw[k];
  const bool negative = is_ply_signed_type(type) && (raw[bytes - 1] & 0x80);
  value = negative ? -static_cast<long long>((~bits & ((1ull << (8 * bytes - 1)) - 1)) + 1)
                   : static_cast<long long>(bits);
  return true;
}

// OpenMesh reads a list's length into an unsigned int and reads that many
// entries whatever the file holds, so a negative or huge length (ASCII "-7",
// a binary int length 2^31) exhausts memory: every list length is checked
// against the file's size first. A body that ends early is left to OpenMesh,
// which reports it.
void check_ply_list_lengths(std::istream& in, const std::vector<PlyElement>& elements, bool ascii,
                            bool big_endian, std::uintmax_t size, const std::string& path) {
  long long value = 0;
  for (const PlyElement& element : elements) {
    for (std::uintmax_t row = 0; row < element.count; ++row) {
      for (const PlyProperty& property : element.properties) {
        std::uintmax_t entries = 1;
        if (!property.length_type.empty()) {
          if (!read_ply_value(in, property.length_type, ascii, big_endian, value, path, element, row)) return;
          if (value < 0 || static_cast<std::uintmax_t>(value) > size)
            throw InputError(path, element.name + " " + std::to_string(row) + " has a list of length " +
                                       std::to_string(value) +
                                       (value < 0 ? "" : ", more than a file of " + std::to_string(size) +
                                                             " bytes can hold"));
          entries = static_cast<std::uintmax_t>(value);
        }
        for (std::uintmax_t k = 0; k < entries; ++k)
          if (!read_ply_value(in, property.type, ascii, big_endian, value, path, element, row)) return;
      }
    }
  }
}

// OpenMesh's PLY and STL readers loop over the declared element counts; check
// them against the file's size first so a hostile header cannot exhaust memory.
void check_declared_counts(const std::string& path, const std::string& ext, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  if (ext == ".stl") {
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
    return;
  }
  // PLY: OpenMesh's header parser indexes the last element without checking
  // that there is one, and loops forever on a type or a format it does not
  // know, so the header is checked line by line against the PLY grammar
  // first; each element's count is checked against the file's size.
  std::string line;
  std::getline(in, line);
  if (line != "ply" && line != "ply\r") throw InputError(path, "not a PLY file: the first line is not 'ply'");
  bool ascii = false, big_endian = false, has_format = false;
  std::vector<PlyElement> elements;
  std::uintmax_t min_bytes = 0;
  for (int number = 2; std::getline(in, line) && number <= 1000; ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto malformed = [&](const std::string& problem) {
      return InputError(path, "PLY header line " + std::to_string(number) + ": " + problem);
    };
    std::istringstream fields(line);
    std::string word, name, extra;
    fields >> word;
    if (word == "comment" || word == "obj_info") continue;
    if (word == "format") {
      std::string version;
      if (!(fields >> name >> version) || (fields >> extra) || version != "1.0" ||
          (name != "ascii" && name != "binary_little_endian" && name != "binary_big_endian"))
        throw malformed("not 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      ascii = name == "ascii";
      big_endian = name == "binary_big_endian";
      has_format = true;
    } else if (word == "element") {
      std::string count_text;
      unsigned long long count = 0;
      const bool read = (fields >> name >> count_text) && !(fields >> extra);
      if (!read || count_text.find_first_not_of("0123456789") != std::string::npos ||
          std::from_chars(count_text.data(), count_text.data() + count_text.size(), count).ec != std::errc())
        throw malformed("not 'element <name> <count>'");
      // Compared one by one before summing, so that huge counts cannot wrap around.
      const std::uintmax_t element_bytes = ascii ? 2 : 1;
      if (count > size / element_bytes || (min_bytes += count * element_bytes) > size)
        throw InputError(path, "the PLY header declares " + std::to_string(count) + " " + name +
                                   " elements, more than a file of " + std::to_string(size) + " bytes can hold");
      elements.push_back({name, count, {}});
    } else if (word == "property") {
      PlyProperty property;
      if (elements.empty()) throw malformed("a property before any element");
      const bool list = (fields >> property.type) && property.type == "list";
      if (list && !(fields >> property.length_type >> property.type))
        throw malformed("not 'property list <type> <type> <name>'");
      if (!(fields >> name) || (fields >> extra) || ply_type_bytes(property.type) == 0 ||
          (list && (ply_type_bytes(property.length_type) == 0 || is_ply_float_type(property.length_type))))
        throw malformed("not 'property [list <integer type>] <type> <name>' with PLY types");
      elements.back().properties.push_back(property);
    } else if (word == "end_header") {
      if (!has_format) throw malformed("end_header before the format line");
      // OpenMesh starts the body right after the keyword, so text after it
      // on the line would shift every value read below against OpenMesh's.
      if (fields >> extra) throw malformed("text after end_header");
      check_ply_list_lengths(in, elements, ascii, big_endian, size, path);
      return;
    } else {
      throw malformed("unknown keyword '" + word + "'");
    }
  }
  throw InputError(path, "PLY header without end_header");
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
    throw InputError(path, "unknown mesh format '" + lowercase_extension(path) +
                               "' (supported: .obj .off .ply .stl)");
  if (!std::ifstream(path)) throw InputError(path, "cannot open the file for reading");
  if (std::filesystem::file_size(path, ec) == 0) throw InputError(path, "the file is empty");

  const std::string ext = lowercase_extension(path);
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ext == ".obj" || ext == ".off") {
    std::ifstream in(path);
    return ext == ".obj" ? parse_obj(in, path) : parse_off(in, path, size);
  }
  check_declared_counts(path, ext, size);
  PolygonSoup soup;
  SoupImporter importer(soup);
  om::IO::Options options;
  if (!om::IO::IOManager().read(path, importer, options))
    throw InputError(path, "cannot parse it as " + lowercase_extension(path).substr(1) + " (malformed file)");
  return soup;
}

}  // namespace patchseg
