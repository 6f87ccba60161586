// The default weights: the paper's cotangent map wherever it is one-to-one,
// the intrinsic Delaunay map exactly where it folds.

#include <catch2/catch.hpp>
#include <filesystem>

#include "host/descriptors/average_geodesic_distance.hpp"
#include "host/geometry/surface_geometry.hpp"
#include "host/grid_maps/grid_map_builder.hpp"
#include "host/grid_maps/patch_grid_builder.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "host/param/harmonic_map.hpp"

using namespace patchseg;

namespace {

struct ThreeMaps {
  PlanarMap cotangent, intrinsic, fallback;
  bool solved = false;
};

ThreeMaps map_three_ways(const TriangleMesh& patch, const std::vector<int>& loop) {
  ThreeMaps maps;
  HarmonicMapOptions options;
  options.weights = HarmonicWeights::kCotangent;
  maps.solved = harmonic_map(patch, loop, 0, options, maps.cotangent);
  options.weights = HarmonicWeights::kIntrinsicDelaunay;
  maps.solved = harmonic_map(patch, loop, 0, options, maps.intrinsic) && maps.solved;
  maps.solved = harmonic_map(patch, loop, 0, HarmonicMapOptions{}, maps.fallback) && maps.solved;
  return maps;
}

void require_same(const PlanarMap& a, const PlanarMap& b) {
  REQUIRE(a.faces == b.faces);
  REQUIRE(a.uv.size() == b.uv.size());
  for (std::size_t v = 0; v < a.uv.size(); ++v)
    if (a.uv[v].allFinite() || b.uv[v].allFinite()) REQUIRE(a.uv[v] == b.uv[v]);
  REQUIRE(a.flipped_faces == b.flipped_faces);
}

}  // namespace

TEST_CASE("the default harmonic map falls back to intrinsic Delaunay only where cotangent folds", "[param][shared]") {
  const std::string path =
      std::string(PATCHSEG_SHARED_DATA) + "/human_seg/train/MIT_animation__meshes_bouncing__meshes__mesh_0020.obj";
  if (!std::filesystem::exists(path)) {
    WARN("shared data absent: " << path);
    return;
  }
  const TriangleMesh mesh = load_mesh(path).working;
  const SurfaceGeometry geometry(mesh);
  const MeshTopology& topology = geometry.topology();
  const FlowField flow = compute_flow_field(geometry, average_geodesic_distance(geometry).distance);
  PatchGridOptions options;
  options.patch.area_divisor = 50;
  PatchGridBuilder builder(mesh, topology, flow, options);
  GridMaps grid = make_empty_grid_maps(1, options.grid.resolution);
  int folded = 0, kept = 0;
  for (int v = 0; v < mesh.num_vertices(); v += 3) {
    if (!builder.build(v, grid.cell_vertices, grid.cell_weights).disk) continue;
    const ThreeMaps maps = map_three_ways(builder.patch().mesh, builder.topology().loops[0]);
    if (!maps.solved) continue;
    if (maps.cotangent.flipped_faces == 0) {
      require_same(maps.fallback, maps.cotangent);
      ++kept;
    } else {
      require_same(maps.fallback, maps.intrinsic);
      ++folded;
    }
  }
  CHECK(kept > 0);
  CHECK(folded > 0);  // about 18 % of this mesh's disk patches fold with cotangent weights at m = 50
}
