#include <catch2/catch.hpp>

#include "host/patch/center_fan.hpp"
#include "tests/host/patch/patch_test_support.hpp"

using namespace patchseg;

TEST_CASE("the fan of an interior planar vertex closes at 2 pi from its lowest face", "[patch]") {
  const TriangleMesh mesh = make_plane_grid(8, 8, 1.0, 1.0, 0.3, 5);
  const MeshTopology topology = build_topology(mesh);
  const LocalPatch patch = test::planar_patch(mesh, topology, 4 * 9 + 4, 0.2);
  const CenterFan fan = center_fan(patch);
  CHECK(fan.closed);
  REQUIRE(fan.wedges.size() == 6);
  CHECK(fan.total_angle == Approx(2.0 * std::numbers::pi).epsilon(1e-12));
  CHECK(fan.wedges[0].start_angle == 0.0);
  // The first wedge is the lowest-index incident face, as in GeodesicResult.
  int lowest = patch.mesh.num_faces();
  for (int f = 0; f < patch.mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (patch.mesh.faces(f, k) == 0) lowest = std::min(lowest, f);
  CHECK(fan.wedges[0].face == lowest);
  for (std::size_t i = 0; i < fan.wedges.size(); ++i) {
    const CenterFan::Wedge& w = fan.wedges[i];
    // Consecutive wedges share an edge; the start angle is the source angle of the first corner.
    CHECK(w.second == fan.wedges[(i + 1) % fan.wedges.size()].first);
    CHECK(w.start_angle == Approx(i == 0 ? 0.0 : patch.source_angle[w.first]).margin(1e-12));
  }
}

TEST_CASE("the fan of a corner vertex is open and spans its corner angle", "[patch]") {
  const TriangleMesh mesh = make_plane_grid(3, 3, 1.0, 1.0);
  const MeshTopology topology = build_topology(mesh);
  const LocalPatch patch = test::planar_patch(mesh, topology, 0, 0.5);
  const CenterFan fan = center_fan(patch);
  CHECK_FALSE(fan.closed);
  CHECK(fan.total_angle == Approx(0.5 * std::numbers::pi));
  CHECK(fan.wedges.size() == 2);
}
