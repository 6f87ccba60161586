// ICH against CGAL's Surface_mesh_shortest_path (an independent exact
// implementation) on real human meshes from the shared data set.

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "host/geodesic/ich_geodesic.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "tests/host/geodesic/geodesic_test_support.hpp"
#include "tests/support/cgal_geodesic_peer.hpp"

using namespace patchseg;

namespace {

using namespace cgal_peer;

std::vector<std::string> sample_meshes(std::size_t count) {
  const std::filesystem::path dir = std::filesystem::path(PATCHSEG_SHARED_DATA) / "human_seg" / "train";
  std::vector<std::string> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".obj") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  // Spread the picks over the data set (different sources: MIT, FAUST, SCAPE, Adobe).
  std::vector<std::string> picks;
  for (std::size_t i = 0; i < count && !files.empty(); ++i) picks.push_back(files[i * files.size() / count]);
  return picks;
}

}  // namespace

TEST_CASE("ICH distances match CGAL's exact geodesics on human meshes", "[geodesic][cgal]") {
  const std::vector<std::string> meshes = sample_meshes(6);
  if (meshes.empty()) {
    WARN("shared data absent (" PATCHSEG_SHARED_DATA "/human_seg/train): skipped");
    return;
  }
  int tested = 0;
  for (const std::string& path : meshes) {
    const ValidatedMesh validated = load_mesh(path);
    // CGAL's halfedge mesh cannot hold a vertex where several fans meet, while ICH
    // lets paths pass through it; such meshes are not comparable.
    if (validated.has(MeshProblem::kNonManifoldVertex)) continue;
    ++tested;
    const TriangleMesh& mesh = validated.working;
    CgalMesh cgal_mesh = to_cgal(mesh);
    REQUIRE(static_cast<int>(cgal_mesh.number_of_faces()) == mesh.num_faces());
    const double scale = test::mean_edge_length(mesh);
    IchGeodesicSolver solver(mesh);
    GeodesicResult result;
    const int nv = mesh.num_vertices();
    for (const int source : {0, nv / 3, (2 * nv) / 3 + 1}) {
      solver.compute(source, {}, result);
      ShortestPath reference(cgal_mesh);
      reference.add_source_point(CgalMesh::Vertex_index(source));
      reference.build_sequence_tree();
      double worst = 0;
      int compared = 0;
      for (int v = 0; v < nv; ++v) {
        const double expected = reference.shortest_distance_to_source_points(CgalMesh::Vertex_index(v)).first;
        if (expected < 0) {  // CGAL: not reachable from the source
          CHECK(result.distance[v] == std::numeric_limits<double>::infinity());
          continue;
        }
        worst = std::max(worst, test::rel_diff(result.distance[v], expected, scale));
        ++compared;
      }
      INFO(path << " source " << source << ": " << compared << " vertices, worst relative difference " << worst);
      CHECK(worst <= test::kCgalRelTol);
    }
  }
  CHECK(tested >= 3);
}
