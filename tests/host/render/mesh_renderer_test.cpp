#include <catch2/catch.hpp>

#include "host/core/error.hpp"
#include "host/render/mesh_renderer.hpp"

using namespace patchseg;

namespace {

TriangleMesh two_triangles() {
  // A big triangle at z = 0 and a small one in front of it (z = 1, nearer a
  // camera looking along -z), listed after it, then before it.
  TriangleMesh mesh;
  mesh.vertices.resize(6, 3);
  mesh.vertices << -1, -1, 0, 1, -1, 0, 0, 1, 0, -0.2, -0.2, 1, 0.2, -0.2, 1, 0, 0.2, 1;
  mesh.faces.resize(2, 3);
  mesh.faces << 0, 1, 2, 3, 4, 5;
  return mesh;
}

}  // namespace

TEST_CASE("the renderer fills faces with their shaded colour and keeps the nearest", "[render]") {
  TriangleMesh mesh = two_triangles();
  MeshRenderOptions options;
  options.width = options.height = 64;
  MeshView view;
  view.focus_center = Eigen::Vector3d::Zero();
  view.focus_radius = 1.0;
  const Rgb red{200, 0, 0}, blue{0, 0, 200};
  const FaceData<Rgb> colors(std::vector<Rgb>{red, blue});
  for (bool reversed : {false, true}) {
    if (reversed) {
      mesh.faces.row(0) << 3, 4, 5;
      mesh.faces.row(1) << 0, 1, 2;
    }
    const FaceData<Rgb> c = reversed ? FaceData<Rgb>(std::vector<Rgb>{blue, red}) : colors;
    const RgbImage image = render_mesh(mesh, c, view, options);
    // Faces face the camera: full shading.
    CHECK(image.at(32, 31) == blue);              // centre: the near triangle
    CHECK(image.at(32, 14) == red);               // upper part of the big triangle only
    CHECK(image.at(1, 1) == options.background);  // outside both
  }
}

TEST_CASE("the back view mirrors the front view", "[render]") {
  const TriangleMesh mesh = two_triangles();
  MeshRenderOptions options;
  options.width = options.height = 48;
  const FaceData<Rgb> colors(std::vector<Rgb>{{200, 0, 0}, {0, 0, 200}});
  const RgbImage front = render_mesh(mesh, colors, front_view(), options);
  const RgbImage back = render_mesh(mesh, colors, back_view(), options);
  // From behind, the big triangle hides the small one.
  CHECK(front.at(24, 24) == Rgb{0, 0, 200});
  CHECK(back.at(24, 24) == Rgb{200, 0, 0});
  CHECK_THROWS_AS(render_mesh(mesh, FaceData<Rgb>(1), front_view(), options), Error);
}

TEST_CASE("two renders side by side are the two views' pictures, left then right", "[render]") {
  const TriangleMesh mesh = two_triangles();
  const FaceData<Rgb> colors(2, Rgb{200, 0, 0});
  MeshRenderOptions options;
  options.width = 40;
  options.height = 30;
  const RgbImage front = render_mesh(mesh, colors, front_view(), options);
  const RgbImage back = render_mesh(mesh, colors, back_view(), options);
  const RgbImage both = render_side_by_side(mesh, colors, front_view(), back_view(), options);
  REQUIRE(both.width == 80);
  REQUIRE(both.height == 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      CHECK(both.at(x, y) == front.at(x, y));
      CHECK(both.at(x + 40, y) == back.at(x, y));
    }
}
