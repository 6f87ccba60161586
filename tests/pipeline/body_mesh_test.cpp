// The body of a raw mesh: debris and vertices in no face left out and
// labelled from the nearest body point afterwards, the body at unit scale
// whatever the file's unit, and the meshes without a body refused.

#include "pipeline/body_mesh.hpp"

#include <catch2/catch.hpp>
#include <random>
#include <string>

#include "host/core/error.hpp"
#include "host/mesh/mannequin.hpp"
#include "host/mesh/mesh_geometry.hpp"

using namespace patchseg;
using namespace patchseg::pipeline;

namespace {

const TriangleMesh& scan_figure() {
  static const TriangleMesh mesh = [] {
    MannequinOptions m;
    m.cell_size = 0.1;  // one closed component at this spacing
    return make_mannequin(m).mesh;
  }();
  return mesh;
}

PolygonSoup soup_of(const TriangleMesh& mesh, double scale = 1) {
  PolygonSoup soup;
  for (int v = 0; v < mesh.num_vertices(); ++v) soup.points.push_back(scale * mesh.vertex(v));
  for (int f = 0; f < mesh.num_faces(); ++f)
    soup.polygons.push_back({mesh.faces(f, 0), mesh.faces(f, 1), mesh.faces(f, 2)});
  return soup;
}

// Adds `count` small triangles (edge about `size`) at random places around
// the figure, and `stray` vertices in no face.
void add_debris(PolygonSoup& soup, int count, double size, int stray, unsigned seed = 3) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> place(-1.0, 2.5), jitter(-size, size);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d centre(place(random), place(random), place(random));
    const int first = static_cast<int>(soup.points.size());
    for (int k = 0; k < 3; ++k)
      soup.points.push_back(centre + Eigen::Vector3d(jitter(random), jitter(random), jitter(random)));
    soup.polygons.push_back({first, first + 1, first + 2});
  }
  for (int i = 0; i < stray; ++i) soup.points.emplace_back(place(random), place(random), place(random));
}

double bounding_diagonal(const Positions& p) { return (p.colwise().maxCoeff() - p.colwise().minCoeff()).norm(); }

}  // namespace

TEST_CASE("the body leaves debris and vertices in no face out", "[pipeline][body]") {
  PolygonSoup soup = soup_of(scan_figure());
  add_debris(soup, 20, 0.01, 50);
  const ValidatedMesh mesh = validate_mesh(soup, "scan.obj");
  const BodyMesh body = extract_body(mesh);
  CHECK(body.counts.components == 1);
  CHECK(body.counts.debris_components == 20);
  CHECK(body.counts.debris_faces == 20);
  CHECK(body.counts.stray_vertices == 50);
  CHECK_FALSE(body.counts.complete());
  CHECK(body.counts.debris_area_share > 0);
  CHECK(body.counts.debris_area_share < 0.01);
  REQUIRE(body.mesh.num_vertices() == scan_figure().num_vertices());
  REQUIRE(body.mesh.num_faces() == scan_figure().num_faces());
  CHECK(body.vote_faces.rows() == scan_figure().num_faces());
  // The figure's vertices, in order, at unit diagonal around the origin.
  CHECK(bounding_diagonal(body.mesh.vertices) == Approx(1).epsilon(1e-12));
  CHECK((body.mesh.vertices.colwise().maxCoeff() + body.mesh.vertices.colwise().minCoeff()).norm() ==
        Approx(0).margin(1e-12));
  for (int v = 0; v < scan_figure().num_vertices(); ++v) {
    REQUIRE(body.input_vertex[v] == v);
    REQUIRE(body.body_vertex[v] == v);
    const Eigen::Vector3d back = body.frame.centre + body.frame.diagonal() * body.mesh.vertex(v);
    REQUIRE((back - scan_figure().vertex(v)).norm() < 1e-12);
  }
  for (int v = scan_figure().num_vertices(); v < mesh.input.num_vertices(); ++v) REQUIRE(body.body_vertex[v] == -1);
  const std::string text = describe_left_out(body.counts, "took the labels of the nearest point of the body surface");
  CHECK(text.find("20 debris components (20 faces") != std::string::npos);
  CHECK(text.find("50 vertices in no face took the labels of the nearest point of the body surface") !=
        std::string::npos);
  CHECK(text.find("; the body is 1 component of " + std::to_string(scan_figure().num_faces()) + " faces") !=
        std::string::npos);
  CHECK(describe_left_out(extract_body(validate_mesh(soup_of(scan_figure()), "clean.obj")).counts, "went").empty());
}

TEST_CASE("the component threshold is a share of the largest component's area", "[pipeline][body]") {
  // A second figure at a tenth of the size has a hundredth of the area.
  PolygonSoup soup = soup_of(scan_figure());
  const PolygonSoup small = soup_of(scan_figure(), 0.1);
  const int offset = static_cast<int>(soup.points.size());
  for (const Eigen::Vector3d& p : small.points) soup.points.push_back(p + Eigen::Vector3d(3, 0, 0));
  for (std::vector<int> polygon : small.polygons) {
    for (int& v : polygon) v += offset;
    soup.polygons.push_back(polygon);
  }
  const ValidatedMesh mesh = validate_mesh(soup, "two.obj");
  BodyOptions keep, drop;
  keep.min_component_share = 0.005;
  drop.min_component_share = 0.02;
  CHECK(extract_body(mesh, keep).counts.components == 2);
  CHECK(extract_body(mesh, keep).counts.complete());
  const BodyMesh dropped = extract_body(mesh, drop);
  CHECK(dropped.counts.components == 1);
  CHECK(dropped.counts.debris_components == 1);
  CHECK(dropped.counts.debris_area_share == Approx(0.01 / 1.01).epsilon(0.01));
}

TEST_CASE("the body is the same at every unit of length", "[pipeline][body]") {
  const BodyMesh unit = extract_body(validate_mesh(soup_of(scan_figure()), "unit.obj"));
  for (const double scale : {1e-6, 1e6, 1e30, 1e38}) {
    INFO("scale " << scale);
    const BodyMesh body = extract_body(validate_mesh(soup_of(scan_figure(), scale), "scaled.obj"));
    REQUIRE(body.mesh.num_vertices() == unit.mesh.num_vertices());
    CHECK((body.mesh.vertices - unit.mesh.vertices).cwiseAbs().maxCoeff() < 1e-14);
    CHECK(body.frame.diagonal() == Approx(unit.frame.diagonal() * scale).epsilon(1e-12));
  }
  // Coordinates near the largest double: the extent is measured without overflow.
  PolygonSoup huge;
  huge.points = {{-1e308, 0, 0}, {1e308, 0, 0}, {0, 1e308, 0}, {0, 0, 1e308}};
  huge.polygons = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const BodyMesh body = extract_body(validate_mesh(huge, "huge.obj"));
  CHECK(body.mesh.vertices.allFinite());
  CHECK(total_area(body.mesh) > 0.1);
}

TEST_CASE("a mesh without a body is refused, naming the file", "[pipeline][body]") {
  // Faces on a line: validation finds no surface.
  PolygonSoup flat;
  flat.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  flat.polygons = {{0, 1, 2}, {1, 2, 3}};
  CHECK_THROWS_WITH(validate_mesh(flat, "flat.obj"), Catch::Contains("flat.obj: ") && Catch::Contains("zero area"));
  // Forty equal pieces: no body among them.
  PolygonSoup pieces;
  for (int i = 0; i < 40; ++i) {
    const int first = static_cast<int>(pieces.points.size());
    pieces.points.insert(pieces.points.end(), {{2.0 * i, 0, 0}, {2.0 * i + 1, 0, 0}, {2.0 * i, 1, 0}});
    pieces.polygons.push_back({first, first + 1, first + 2});
  }
  CHECK_THROWS_WITH(extract_body(validate_mesh(pieces, "pieces.obj")),
                    "pieces.obj: has no body: 40 components of similar size (the largest is 2.5% of the surface)");
}

TEST_CASE("what the body left out takes the labels of the nearest body point", "[pipeline][body]") {
  PolygonSoup soup = soup_of(scan_figure());
  const int nv = static_cast<int>(soup.points.size());
  // A vertex in no face just off body vertex 10, and a debris triangle just
  // off body face 20.
  soup.points.push_back(scan_figure().vertex(10) + Eigen::Vector3d(1e-4, 0, 0));
  const Eigen::Vector3d centroid =
      (scan_figure().vertex(scan_figure().faces(20, 0)) + scan_figure().vertex(scan_figure().faces(20, 1)) +
       scan_figure().vertex(scan_figure().faces(20, 2))) /
      3;
  for (int k = 0; k < 3; ++k) soup.points.push_back(centroid + 1e-4 * Eigen::Vector3d::Unit(k));
  soup.polygons.push_back({nv + 1, nv + 2, nv + 3});
  const ValidatedMesh mesh = validate_mesh(soup, "scan.obj");
  const BodyMesh body = extract_body(mesh);
  REQUIRE(body.counts.stray_vertices == 1);
  REQUIRE(body.counts.debris_components == 1);

  // Probabilities: one-hot, class = body vertex mod 8; face labels 1 + face mod 8.
  const int classes = 8;
  VertexProbabilities probabilities(static_cast<std::size_t>(body.mesh.num_vertices()), classes);
  for (int v = 0; v < body.mesh.num_vertices(); ++v) probabilities(static_cast<std::size_t>(v), v % classes) = 1;
  FaceData<int> face_labels(static_cast<std::size_t>(body.vote_faces.rows()));
  for (std::size_t f = 0; f < face_labels.size(); ++f) face_labels[f] = 1 + static_cast<int>(f % classes);

  const InputLabels labels = carry_to_input(mesh, body, probabilities, face_labels, true);
  REQUIRE(labels.probabilities.rows() == static_cast<std::size_t>(mesh.input.num_vertices()));
  REQUIRE(labels.face_labels.size() == static_cast<std::size_t>(mesh.input.num_faces()));
  for (int v = 0; v < nv; ++v) REQUIRE(labels.probabilities.argmax(v) == v % classes);
  CHECK(labels.probabilities.argmax(nv) == 10 % classes);
  CHECK(labels.probabilities(nv, 10 % classes) == Approx(1).margin(1e-2));
  for (int f = 0; f < scan_figure().num_faces(); ++f) REQUIRE(labels.face_labels[f] == 1 + f % classes);
  CHECK(labels.face_labels[scan_figure().num_faces()] == 1 + 20 % classes);

  const InputLabels unlabelled = carry_to_input(mesh, body, probabilities, face_labels, false);
  for (int c = 0; c < classes; ++c) CHECK(unlabelled.probabilities(nv, c) == 0);
  CHECK(unlabelled.face_labels[scan_figure().num_faces()] == 0);
  CHECK(unlabelled.face_labels[0] == 1);
}
