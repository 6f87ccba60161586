// The features of a file's mesh: a row per file vertex, the body's
// descriptors in their rows and NaN for a vertex the body left out.

#include "pipeline/mesh_features.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "host/mesh/mannequin.hpp"

using namespace patchseg;

TEST_CASE("mesh_features: body rows in file order, NaN for a vertex in no face", "[pipeline][mesh_features]") {
  MannequinOptions figure_options;
  figure_options.cell_size = 0.1;  // one closed component at this spacing
  const TriangleMesh figure = make_mannequin(figure_options).mesh;
  // A vertex in no face first, so every body vertex sits one row later in the file.
  PolygonSoup soup;
  soup.points.emplace_back(5.0, 5.0, 5.0);
  for (int v = 0; v < figure.num_vertices(); ++v) soup.points.push_back(figure.vertex(v));
  for (int f = 0; f < figure.num_faces(); ++f)
    soup.polygons.push_back({figure.faces(f, 0) + 1, figure.faces(f, 1) + 1, figure.faces(f, 2) + 1});
  const ValidatedMesh mesh = validate_mesh(soup, "figure.obj");

  const pipeline::MeshFeatures features = pipeline::mesh_features(mesh);
  REQUIRE(features.rows.rows() == figure.num_vertices() + 1);
  REQUIRE(features.rows.cols() == features.descriptors.num_channels());
  CHECK(features.descriptors.num_channels() == 31);  // WCA
  CHECK(features.body.counts.stray_vertices == 1);
  for (int c = 0; c < features.rows.cols(); ++c) CHECK(std::isnan(features.rows(0, c)));
  for (std::size_t v = 0; v < features.body.input_vertex.size(); ++v) {
    const int row = features.body.input_vertex[v];
    CHECK(row >= 1);
    CHECK(features.rows.row(row) == features.descriptors.values.row(static_cast<Eigen::Index>(v)));
  }
}
