#include "host/mesh/text_mesh_parsers.hpp"

#include <charconv>
#include <cstdint>
#include <limits>
#include <cmath>
#include <sstream>

#include "host/core/error.hpp"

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
    if (!parse_double(token, p[k])) fail(path, line, "'" + token + "' is not a number");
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
          fail(path, line, "'" + corner + "' is not a vertex index");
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
    if (!parse_int(token, value) || value < 0) fail(path, line, std::string("bad ") + what + " '" + token + "'");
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
    fail(path, line, "the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                         " faces, more than a file of " + std::to_string(file_size) + " bytes can hold");

  PolygonSoup soup;
  soup.points.reserve(static_cast<std::size_t>(nv));
  for (long long v = 0; v < nv; ++v) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) {
      std::string token;
      if (!next_token(token)) fail(path, line, "the file ends after " + std::to_string(v) + " of " +
                                                   std::to_string(nv) + " vertices");
      if (!parse_double(token, p[k])) fail(path, line, "'" + token + "' is not a number");
    }
    soup.points.push_back(p);
    // Colours or normals after the coordinates end with the line.
    fields.setstate(std::ios::eofbit);
  }
  soup.polygons.reserve(static_cast<std::size_t>(nf));
  for (long long f = 0; f < nf; ++f) {
    std::string token;
    long long corners = 0;
    if (!next_token(token)) fail(path, line, "the file ends after " + std::to_string(f) + " of " +
                                                 std::to_string(nf) + " faces");
    if (!parse_int(token, corners) || corners < 1 || corners > 1000)
      fail(path, line, "bad face size '" + token + "'");
    std::vector<int> polygon;
    for (long long k = 0; k < corners; ++k) {
      long long index = 0;
      if (!next_token(token)) fail(path, line, "the file ends inside a face");
      if (!parse_int(token, index)) fail(path, line, "'" + token + "' is not a vertex index");
      polygon.push_back(clamp_index(index));
    }
    soup.polygons.push_back(std::move(polygon));
    fields.setstate(std::ios::eofbit);
  }
  return soup;
}

}  // namespace patchseg
