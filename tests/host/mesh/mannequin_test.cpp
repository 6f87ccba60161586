#include <catch2/catch.hpp>
#include <set>

#include "host/mesh/mannequin.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_reader.hpp"
#include "host/mesh/mesh_stats.hpp"
#include "host/mesh/mesh_validation.hpp"

using namespace patchseg;

namespace {

PolygonSoup to_soup(const TriangleMesh& mesh) {
  PolygonSoup soup;
  for (int v = 0; v < mesh.num_vertices(); ++v) soup.points.push_back(mesh.vertex(v));
  for (int f = 0; f < mesh.num_faces(); ++f)
    soup.polygons.push_back({mesh.faces(f, 0), mesh.faces(f, 1), mesh.faces(f, 2)});
  return soup;
}

}  // namespace

TEST_CASE("the mannequin is one closed, outward, labelled surface", "[mesh][mannequin]") {
  for (unsigned seed : {0u, 3u}) {
    INFO("seed " << seed);
    const Mannequin figure = make_mannequin({.seed = seed, .cell_size = 0.045});
    const ValidatedMesh checked = validate_mesh(to_soup(figure.mesh), "mannequin");
    for (const auto& issue : checked.issues) {
      INFO(to_string(issue.problem) << ": " << issue.detail);
      // Marching tetrahedra can leave slivers, but never holes, folds or extra pieces.
      CHECK((issue.problem == MeshProblem::kZeroAreaFace));
    }
    CHECK(signed_volume(figure.mesh) > 0.0);
    const double height = figure.mesh.vertices.col(1).maxCoeff() - figure.mesh.vertices.col(1).minCoeff();
    CHECK(height == Approx(1.8).epsilon(0.05));
    const std::set<int> labels(figure.vertex_labels.begin(), figure.vertex_labels.end());
    CHECK(labels == std::set<int>{1, 2, 3, 4, 5, 6, 7, 8});
    // The head is on top and the feet at the bottom.
    int top = 0, bottom = 0;
    for (int v = 0; v < figure.mesh.num_vertices(); ++v) {
      if (figure.mesh.vertices(v, 1) > figure.mesh.vertices(top, 1)) top = v;
      if (figure.mesh.vertices(v, 1) < figure.mesh.vertices(bottom, 1)) bottom = v;
    }
    CHECK(figure.vertex_labels[top] == 1);
    CHECK(figure.vertex_labels[bottom] == 8);
  }
}

TEST_CASE("every pose is a topological sphere", "[mesh][mannequin]") {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    INFO("seed " << seed);
    const Mannequin figure = make_mannequin({.seed = seed, .cell_size = 0.04});
    const MeshStats stats = compute_mesh_stats(validate_mesh(to_soup(figure.mesh), "mannequin"));
    CHECK(stats.components == 1);
    CHECK(stats.euler_characteristic == 2);
  }
}

TEST_CASE("different seeds give different poses", "[mesh][mannequin]") {
  const Mannequin a = make_mannequin({.seed = 1, .cell_size = 0.05});
  const Mannequin b = make_mannequin({.seed = 2, .cell_size = 0.05});
  CHECK(a.mesh.num_vertices() != b.mesh.num_vertices());
}
