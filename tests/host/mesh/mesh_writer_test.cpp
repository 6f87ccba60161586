#include "host/mesh/mesh_writer.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "host/core/error.hpp"
#include "host/mesh/mesh_primitives.hpp"
#include "host/mesh/mesh_reader.hpp"
#include "tests/support/temp_path.hpp"

using namespace patchseg;

namespace {

std::string written(const std::string& name) {
  return patchseg::testing::temp_path("patchseg_mesh_writer_test", name).string();
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The mesh read back equals `mesh`: the same points (to the digits written) and triangles.
void check_reads_back(const std::string& path, const TriangleMesh& mesh) {
  const PolygonSoup soup = read_polygon_soup(path);
  REQUIRE(soup.points.size() == static_cast<std::size_t>(mesh.num_vertices()));
  REQUIRE(soup.polygons.size() == static_cast<std::size_t>(mesh.num_faces()));
  for (int v = 0; v < mesh.num_vertices(); ++v)
    CHECK((soup.points[v] - mesh.vertex(v)).norm() < 1e-12 * (1.0 + mesh.vertex(v).norm()));
  for (int f = 0; f < mesh.num_faces(); ++f)
    CHECK(soup.polygons[f] == std::vector<int>{mesh.faces(f, 0), mesh.faces(f, 1), mesh.faces(f, 2)});
}

}  // namespace

TEST_CASE("meshes written as PLY, OBJ and OFF read back as written", "[mesh][writer]") {
  const TriangleMesh mesh = make_plane_grid(3, 2, 1.5, 0.7, 0.3);
  for (const char* name : {"plane.ply", "plane.obj", "plane.off"}) {
    INFO(name);
    write_mesh(written(name), mesh);
    check_reads_back(written(name), mesh);
  }
}

TEST_CASE("a PLY carries every attribute given, as named properties", "[mesh][writer]") {
  const TriangleMesh mesh = make_plane_grid(1, 1, 1.0, 1.0);
  MeshAttributes a;
  a.vertex_colors = VertexData<std::array<std::uint8_t, 3>>(4, {10, 20, 30});
  a.vertex_labels = VertexData<int>(std::vector<int>{1, 2, 3, 4});
  a.vertex_confidence = VertexData<float>(4, 0.5f);
  a.face_colors = FaceData<std::array<std::uint8_t, 3>>(2, {7, 8, 9});
  a.face_labels = FaceData<int>(std::vector<int>{5, 8});
  const std::string path = written("attributes.ply");
  write_mesh(path, mesh, a);
  const std::string text = text_of(path);
  CHECK(text.find("element vertex 4\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
                  "property uchar green\nproperty uchar blue\nproperty int label\nproperty float confidence\n") !=
        std::string::npos);
  CHECK(text.find("element face 2\nproperty list uchar int vertex_indices\nproperty uchar red\n"
                  "property uchar green\nproperty uchar blue\nproperty int label\n") != std::string::npos);
  CHECK(text.find(" 10 20 30 4 0.5\n") != std::string::npos);  // the last vertex: colour, label, confidence
  CHECK(text.find(" 7 8 9 8\n") != std::string::npos);         // the last face: colour, label
  check_reads_back(path, mesh);
}

TEST_CASE("attributes of the wrong size and unknown formats are refused, writing nothing", "[mesh][writer]") {
  const TriangleMesh mesh = make_plane_grid(1, 1, 1.0, 1.0);
  MeshAttributes a;
  a.face_labels = FaceData<int>(3, 1);
  const std::string path = written("refused.ply");
  std::remove(path.c_str());
  CHECK_THROWS_AS(write_mesh(path, mesh, a), Error);
  CHECK_THROWS_AS(write_mesh(written("refused.stl"), mesh), Error);
  CHECK_FALSE(std::ifstream(path).good());
  // A missing folder is made; a file standing where it would go is an input error.
  std::ofstream(written("in_the_way")) << "a file\n";
  CHECK_THROWS_AS(write_mesh(written("in_the_way/mesh.obj"), mesh), InputError);
}
