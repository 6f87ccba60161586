#include "host/mesh/mesh_parsers.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "host/core/error.hpp"
#include "host/core/message_text.hpp"

namespace patchseg {
namespace {

[[noreturn]] void fail(const std::string& path, long line, const std::string& problem) {
  throw InputError(path, "line " + std::to_string(line) + ": " + problem);
}

// Parses a double token; accepts nan and inf so validation can name them.
bool parse_double(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0';
}

bool parse_int(const std::string& token, long long& value) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last;
}

Eigen::Vector3d parse_point(std::istringstream& fields, const std::string& path, long line) {
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) {
    std::string token;
    if (!(fields >> token)) fail(path, line, "a vertex needs three coordinates");
    if (!parse_double(token, p[k])) fail(path, line, "'" + printable(token) + "' is not a number");
  }
  return p;
}

// A token's index is clamped into int range so that absurd values still read
// as out of range instead of overflowing.
int clamp_index(long long value) {
  constexpr long long kLimit = 1LL << 31;
  if (value >= kLimit) return std::numeric_limits<int>::max();
  if (value < -kLimit) return -1;
  return static_cast<int>(value);
}

// The scalar types of the PLY format.
enum class PlyScalar { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

// A type by its old or its sized name; nullopt for an unknown name.
std::optional<PlyScalar> ply_scalar(const std::string& name) {
  static const std::map<std::string, PlyScalar> kNames = {
      {"char", PlyScalar::kInt8},      {"int8", PlyScalar::kInt8},       {"uchar", PlyScalar::kUint8},
      {"uint8", PlyScalar::kUint8},    {"short", PlyScalar::kInt16},     {"int16", PlyScalar::kInt16},
      {"ushort", PlyScalar::kUint16},  {"uint16", PlyScalar::kUint16},   {"int", PlyScalar::kInt32},
      {"int32", PlyScalar::kInt32},    {"uint", PlyScalar::kUint32},     {"uint32", PlyScalar::kUint32},
      {"float", PlyScalar::kFloat32},  {"float32", PlyScalar::kFloat32}, {"double", PlyScalar::kFloat64},
      {"float64", PlyScalar::kFloat64}};
  const auto it = kNames.find(name);
  if (it == kNames.end()) return std::nullopt;
  return it->second;
}

std::size_t ply_bytes(PlyScalar type) {
  switch (type) {
    case PlyScalar::kInt8:
    case PlyScalar::kUint8:
      return 1;
    case PlyScalar::kInt16:
    case PlyScalar::kUint16:
      return 2;
    case PlyScalar::kInt32:
    case PlyScalar::kUint32:
    case PlyScalar::kFloat32:
      return 4;
    case PlyScalar::kFloat64:
      return 8;
  }
  return 0;
}

bool is_float(PlyScalar type) { return type == PlyScalar::kFloat32 || type == PlyScalar::kFloat64; }

bool fits(PlyScalar type, long long value) {
  switch (type) {
    case PlyScalar::kInt8:
      return value >= INT8_MIN && value <= INT8_MAX;
    case PlyScalar::kUint8:
      return value >= 0 && value <= UINT8_MAX;
    case PlyScalar::kInt16:
      return value >= INT16_MIN && value <= INT16_MAX;
    case PlyScalar::kUint16:
      return value >= 0 && value <= UINT16_MAX;
    case PlyScalar::kInt32:
      return value >= INT32_MIN && value <= INT32_MAX;
    case PlyScalar::kUint32:
      return value >= 0 && value <= UINT32_MAX;
    default:
      return true;
  }
}

struct PlyProperty {
  std::string name;
  PlyScalar type = PlyScalar::kFloat32;  // of the value, or of a list's entries
  std::optional<PlyScalar> length_type;  // set for a list
};

struct PlyElement {
  std::string name;
  std::uintmax_t count = 0;
  std::vector<PlyProperty> properties;

  // The index of the scalar property `property`, or -1.
  int scalar(const std::string& property) const {
    for (std::size_t k = 0; k < properties.size(); ++k)
      if (properties[k].name == property && !properties[k].length_type) return static_cast<int>(k);
    return -1;
  }
  // The fewest bytes a row can take: a value is at least one character and a
  // separator in ASCII; a row of no properties counts one byte so that a huge
  // count of them cannot make the reader spin.
  std::uintmax_t min_row_bytes(bool ascii) const {
    std::uintmax_t bytes = 0;
    for (const PlyProperty& property : properties)
      bytes += ascii ? 2 : ply_bytes(property.length_type ? *property.length_type : property.type);
    return std::max<std::uintmax_t>(bytes, 1);
  }
};

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
};

// Reads the header up to and including the end_header line, checking it
// line by line against the PLY grammar and its counts against the file's size.
PlyHeader read_ply_header(std::istream& in, const std::string& path, std::uintmax_t file_size) {
  std::string line;
  std::getline(in, line);
  if (line != "ply" && line != "ply\r") throw InputError(path, "not a PLY file: the first line is not 'ply'");
  PlyHeader header;
  bool has_format = false;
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
      if (has_format) throw malformed("a second format line");
      if (!header.elements.empty()) throw malformed("the format line after an element");
      if (!(fields >> name >> version) || (fields >> extra) || version != "1.0" ||
          (name != "ascii" && name != "binary_little_endian" && name != "binary_big_endian"))
        throw malformed("not 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      header.format = name == "ascii"                  ? PlyFormat::kAscii
                      : name == "binary_little_endian" ? PlyFormat::kBinaryLittleEndian
                                                       : PlyFormat::kBinaryBigEndian;
      has_format = true;
    } else if (word == "element") {
      std::string count_text;
      unsigned long long count = 0;
      const bool read = (fields >> name >> count_text) && !(fields >> extra);
      if (!read || count_text.find_first_not_of("0123456789") != std::string::npos ||
          std::from_chars(count_text.data(), count_text.data() + count_text.size(), count).ec != std::errc())
        throw malformed("not 'element <name> <count>'");
      for (const PlyElement& element : header.elements)
        if (element.name == name) throw malformed("a second element named '" + printable(name) + "'");
      header.elements.push_back({name, count, {}});
    } else if (word == "property") {
      if (header.elements.empty()) throw malformed("a property before any element");
      PlyProperty property;
      std::string type;
      std::optional<PlyScalar> scalar;
      bool read = static_cast<bool>(fields >> type);
      if (read && type == "list") {
        std::string length_type;
        read = static_cast<bool>(fields >> length_type >> type);
        property.length_type = ply_scalar(length_type);
        if (read && (!property.length_type || is_float(*property.length_type)))
          throw malformed("a list length of type '" + printable(length_type) + "', not an integer PLY type");
      }
      if (read) scalar = ply_scalar(type);
      if (!read || !(fields >> property.name) || (fields >> extra))
        throw malformed("not 'property [list <integer type>] <type> <name>'");
      if (!scalar) throw malformed("'" + printable(type) + "' is not a PLY type");
      property.type = *scalar;
      header.elements.back().properties.push_back(property);
    } else if (word == "end_header") {
      if (!has_format) throw malformed("end_header before the format line");
      if (fields >> extra) throw malformed("text after end_header");
      // Compared one by one before summing, so that huge counts cannot wrap around.
      std::uintmax_t min_bytes = 0;
      for (const PlyElement& element : header.elements) {
        const std::uintmax_t row_bytes = element.min_row_bytes(header.format == PlyFormat::kAscii);
        if (element.count > file_size / row_bytes || (min_bytes += element.count * row_bytes) > file_size)
          throw InputError(path, "the PLY header declares " + std::to_string(element.count) + " " + element.name +
                                     " elements, more than a file of " + std::to_string(file_size) + " bytes can hold");
      }
      return header;
    } else {
      throw malformed("unknown keyword '" + printable(word) + "'");
    }
  }
  throw InputError(path, "PLY header without end_header");
}

// Reads the values of a PLY body one by one, naming the element and row of
// whatever goes wrong.
class PlyBodyReader {
 public:
  PlyBodyReader(std::istream& in, const std::string& path, PlyFormat format) : in_(in), path_(path), format_(format) {}

  void locate(const PlyElement& element, std::uintmax_t row) {
    element_ = &element;
    row_ = row;
  }

  double read(PlyScalar type) {
    if (format_ == PlyFormat::kAscii) return read_ascii(type);
    unsigned char raw[8];
    const std::size_t bytes = ply_bytes(type);
    if (!in_.read(reinterpret_cast<char*>(raw), static_cast<std::streamsize>(bytes))) fail_at_end();
    if ((format_ == PlyFormat::kBinaryBigEndian) != (std::endian::native == std::endian::big))
      std::reverse(raw, raw + bytes);
    switch (type) {
      case PlyScalar::kInt8:
        return decode<std::int8_t>(raw);
      case PlyScalar::kUint8:
        return decode<std::uint8_t>(raw);
      case PlyScalar::kInt16:
        return decode<std::int16_t>(raw);
      case PlyScalar::kUint16:
        return decode<std::uint16_t>(raw);
      case PlyScalar::kInt32:
        return decode<std::int32_t>(raw);
      case PlyScalar::kUint32:
        return decode<std::uint32_t>(raw);
      case PlyScalar::kFloat32:
        return decode<float>(raw);
      case PlyScalar::kFloat64:
        return decode<double>(raw);
    }
    return 0;
  }

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(path_, element_->name + " " + std::to_string(row_) + ": " + problem);
  }

 private:
  template <typename Value>
  static double decode(const unsigned char* raw) {
    Value value;
    std::memcpy(&value, raw, sizeof(Value));
    return static_cast<double>(value);
  }

  double read_ascii(PlyScalar type) {
    if (!(in_ >> token_)) fail_at_end();
    if (is_float(type)) {
      double value = 0;
      if (!parse_double(token_, value)) fail("'" + printable(token_) + "' is not a number");
      return value;
    }
    long long value = 0;
    if (!parse_int(token_, value) || !fits(type, value))
      fail("'" + printable(token_) + "' is not a value of the property's integer type");
    return static_cast<double>(value);
  }

  [[noreturn]] void fail_at_end() const {
    throw InputError(path_, "the file ends in " + element_->name + " " + std::to_string(row_) + " of the " +
                                std::to_string(element_->count) + " its header declares");
  }

  std::istream& in_;
  const std::string& path_;
  PlyFormat format_;
  const PlyElement* element_ = nullptr;
  std::uintmax_t row_ = 0;
  std::string token_;
};

}  // namespace

PolygonSoup parse_obj(std::istream& in, const std::string& path) {
  PolygonSoup soup;
  std::string text;
  long line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::istringstream fields(text);
    std::string record;
    if (!(fields >> record)) continue;
    if (record == "v") {
      soup.points.push_back(parse_point(fields, path, line));
    } else if (record == "f") {
      std::vector<int> polygon;
      std::string corner;
      while (fields >> corner) {
        long long index = 0;
        if (!parse_int(corner.substr(0, corner.find('/')), index) || index == 0)
          fail(path, line, "'" + printable(corner) + "' is not a vertex index");
        // Negative indices count back from the last vertex read so far.
        if (index < 0) index += static_cast<long long>(soup.points.size()) + 1;
        polygon.push_back(clamp_index(index - 1));
      }
      if (polygon.empty()) fail(path, line, "a face without vertices");
      soup.polygons.push_back(std::move(polygon));
    }
  }
  if (in.bad()) throw InputError(path, "read error");
  return soup;
}

PolygonSoup parse_off(std::istream& in, const std::string& path, std::uintmax_t file_size) {
  // Tokens with their line numbers; '#' starts a comment.
  long line = 0;
  std::string text;
  std::istringstream fields;
  const auto next_token = [&](std::string& token) {
    while (!(fields >> token)) {
      if (!std::getline(in, text)) return false;
      ++line;
      text = text.substr(0, text.find('#'));
      fields.clear();
      fields.str(text);
    }
    return true;
  };
  const auto next_count = [&](const char* what) {
    std::string token;
    long long value = 0;
    if (!next_token(token)) fail(path, line, std::string("the file ends before the ") + what);
    if (!parse_int(token, value) || value < 0)
      fail(path, line, std::string("bad ") + what + " '" + printable(token) + "'");
    return value;
  };

  std::string header;
  if (!next_token(header) || header.size() < 3 || header.compare(header.size() - 3, 3, "OFF") != 0)
    fail(path, line, "missing OFF header");
  const long long nv = next_count("vertex count");
  const long long nf = next_count("face count");
  next_count("edge count");
  // Every vertex takes at least 6 bytes ("0 0 0\n") and every face 8 ("3 0 1 2\n").
  // Divisions first: a count near the long long limit must not overflow the product.
  const auto size = static_cast<long long>(file_size);
  if (nv > size / 6 || nf > size / 8 || nv * 6 + nf * 8 > size)
    fail(path, line,
         "the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
             " faces, more than a file of " + std::to_string(file_size) + " bytes can hold");

  PolygonSoup soup;
  soup.points.reserve(static_cast<std::size_t>(nv));
  for (long long v = 0; v < nv; ++v) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) {
      std::string token;
      if (!next_token(token))
        fail(path, line, "the file ends after " + std::to_string(v) + " of " + std::to_string(nv) + " vertices");
      if (!parse_double(token, p[k])) fail(path, line, "'" + printable(token) + "' is not a number");
    }
    soup.points.push_back(p);
    // Colours or normals after the coordinates end with the line.
    fields.setstate(std::ios::eofbit);
  }
  soup.polygons.reserve(static_cast<std::size_t>(nf));
  for (long long f = 0; f < nf; ++f) {
    std::string token;
    long long corners = 0;
    if (!next_token(token))
      fail(path, line, "the file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    if (!parse_int(token, corners) || corners < 1 || corners > 1000)
      fail(path, line, "bad face size '" + printable(token) + "'");
    std::vector<int> polygon;
    for (long long k = 0; k < corners; ++k) {
      long long index = 0;
      if (!next_token(token)) fail(path, line, "the file ends inside a face");
      if (!parse_int(token, index)) fail(path, line, "'" + printable(token) + "' is not a vertex index");
      polygon.push_back(clamp_index(index));
    }
    soup.polygons.push_back(std::move(polygon));
    fields.setstate(std::ios::eofbit);
  }
  return soup;
}

PolygonSoup parse_ply(std::istream& in, const std::string& path, std::uintmax_t file_size) {
  const PlyHeader header = read_ply_header(in, path, file_size);
  const auto find_element = [&](const std::string& name) -> const PlyElement* {
    for (const PlyElement& element : header.elements)
      if (element.name == name) return &element;
    return nullptr;
  };
  const PlyElement* vertices = find_element("vertex");
  const PlyElement* faces = find_element("face");
  if (!vertices) throw InputError(path, "the PLY header declares no vertex element");
  const int coordinate[3] = {vertices->scalar("x"), vertices->scalar("y"), vertices->scalar("z")};
  if (std::count(coordinate, coordinate + 3, -1) > 0)
    throw InputError(path, "the PLY vertex element lacks a scalar x, y or z property");
  int corners = -1;
  if (faces) {
    for (std::size_t k = 0; k < faces->properties.size() && corners < 0; ++k) {
      const PlyProperty& property = faces->properties[k];
      if (property.length_type && (property.name == "vertex_indices" || property.name == "vertex_index"))
        corners = static_cast<int>(k);
    }
    if (corners < 0) throw InputError(path, "the PLY face element has no vertex_indices list");
    if (is_float(faces->properties[corners].type))
      throw InputError(path, "the PLY face element's vertex_indices are not of an integer type");
  }

  PolygonSoup soup;
  PlyBodyReader body(in, path, header.format);
  for (const PlyElement& element : header.elements) {
    // Nothing is reserved by the declared counts: a count the body does not
    // hold would claim memory up front, many times the file's size for rows
    // of a few bytes.
    const bool is_vertex = &element == vertices, is_face = &element == faces;
    for (std::uintmax_t row = 0; row < element.count; ++row) {
      body.locate(element, row);
      Eigen::Vector3d point = Eigen::Vector3d::Zero();
      std::vector<int> polygon;
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const PlyProperty& property = element.properties[k];
        if (!property.length_type) {
          const double value = body.read(property.type);
          for (int axis = 0; axis < 3; ++axis)
            if (is_vertex && coordinate[axis] == static_cast<int>(k)) point[axis] = value;
          continue;
        }
        const double length = body.read(*property.length_type);
        if (length < 0) body.fail("a list of negative length");
        if (length > static_cast<double>(file_size))
          body.fail("a list of length " + std::to_string(static_cast<long long>(length)) + ", more than a file of " +
                    std::to_string(file_size) + " bytes can hold");
        const bool keep = is_face && corners == static_cast<int>(k);
        // Entries are appended as read, so a file that ends early cannot
        // make the list take more memory than it holds.
        for (long long entry = 0; entry < static_cast<long long>(length); ++entry) {
          const double value = body.read(property.type);
          if (keep) polygon.push_back(clamp_index(static_cast<long long>(value)));
        }
        if (keep && polygon.empty()) body.fail("a face without vertices");
      }
      if (is_vertex) soup.points.push_back(point);
      if (is_face) soup.polygons.push_back(std::move(polygon));
    }
  }
  if (in.bad()) throw InputError(path, "read error");
  return soup;
}

}  // namespace patchseg
