#include "host/mesh/mesh_parsers.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <sstream>

#include "host/core/error.hpp"

using namespace patchseg;

namespace {

const std::vector<std::vector<int>> kTetrahedronFaces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};

void check_tetrahedron(const PolygonSoup& soup) {
  REQUIRE(soup.points.size() == 4);
  CHECK(soup.points[1] == Eigen::Vector3d(1, 0, 0));
  CHECK(soup.points[3] == Eigen::Vector3d(0, 0, 1));
  CHECK(soup.polygons == kTetrahedronFaces);
}

// Calls parse(in) and expects an InputError naming "m" whose message holds `part`.
template <typename Parse>
void check_refused(const std::string& text, Parse&& parse, const std::string& part) {
  INFO("input: " << text);
  std::istringstream in(text);
  try {
    parse(in);
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(e.path() == "m");
    CHECK_THAT(e.what(), Catch::Contains(part));
  }
}

}  // namespace

TEST_CASE("OBJ: v and f records, slashes and negative indices, other records ignored", "[mesh][parsers]") {
  std::istringstream in(
      "# a tetrahedron\nv 0 0 0\nv 1 0 0\nvt 0.5 0.5\nv 0 1 0\nv 0 0 1\nvn 0 0 1\n"
      "f 1 3 2\nf 1/1 2/1 4/1\nf -3//1 -2//1 -1//1\ng side\nf 1 4 3\n");
  check_tetrahedron(parse_obj(in, "m"));
  const auto obj = [](std::istream& s) { return parse_obj(s, "m"); };
  check_refused("v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n", obj, "line 2");
  check_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 q\n", obj, "line 4");
}

TEST_CASE("OFF: counts checked against the file size, polygons kept as written", "[mesh][parsers]") {
  const std::string text = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  std::istringstream in(text);
  check_tetrahedron(parse_off(in, "m", text.size()));
  const std::string quad = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  std::istringstream quad_in(quad);
  CHECK(parse_off(quad_in, "m", quad.size()).polygons == std::vector<std::vector<int>>{{0, 1, 2, 3}});
  const std::string huge = "OFF\n2000000000 1 0\n0 0 0\n";
  check_refused(
      huge, [&](std::istream& s) { return parse_off(s, "m", huge.size()); }, "m");
}

TEST_CASE("PLY: ASCII and binary of both byte orders, other properties read past", "[mesh][parsers]") {
  const std::string header_ascii =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string ascii = header_ascii + "0 0 0 9\n1 0 0 9\n0 1 0 9\n0 0 1 9\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  std::istringstream in(ascii);
  check_tetrahedron(parse_ply(in, "m", ascii.size()));

  for (const bool big_endian : {false, true}) {
    INFO("big endian " << big_endian);
    std::string bytes = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                        " 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                        "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
    const auto put = [&](const void* p, std::size_t n) {
      std::string b(static_cast<const char*>(p), n);
      if (big_endian) b.assign(b.rbegin(), b.rend());  // the host is little-endian
      bytes += b;
    };
    const double points[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const auto& p : points)
      for (const double c : p) put(&c, sizeof c);
    for (const auto& f : kTetrahedronFaces) {
      bytes += static_cast<char>(3);
      for (const int v : f) put(&v, sizeof v);
    }
    std::istringstream binary(bytes);
    check_tetrahedron(parse_ply(binary, "m", bytes.size()));
    // Cut short: refused, not read past the end.
    const std::string cut = bytes.substr(0, bytes.size() - 5);
    check_refused(
        cut, [&](std::istream& s) { return parse_ply(s, "m", cut.size()); }, "m");
  }
}
