// bench_ich [MESH] [--sources N] [--reps R]: one full single-source geodesic
// computation (every vertex, no distance limit) by ICH and by CGAL's
// Surface_mesh_shortest_path, on a mesh and on its second Loop subdivision,
// from the same sources in the same run. Prints one JSON line per mesh with
// medians over sources of the per-source median time, and their ratio.
//
// MESH defaults to the first file (in name order) of the shared human_seg
// training set.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "benchmarks/bench_median.hpp"
#include "host/core/error.hpp"
#include "host/geodesic/ich_geodesic.hpp"
#include "host/mesh/loop_subdivision.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "tests/support/cgal_geodesic_peer.hpp"

using namespace patchseg;

namespace {

using namespace cgal_peer;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

using patchseg::bench::median;

std::string default_mesh() {
  const std::filesystem::path dir = std::filesystem::path(PATCHSEG_SHARED_DATA) / "human_seg" / "train";
  std::vector<std::string> files;
  if (std::filesystem::is_directory(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.path().extension() == ".obj") files.push_back(entry.path().string());
  if (files.empty()) throw Error("bench_ich: no mesh given and none found in " + dir.string());
  return *std::min_element(files.begin(), files.end());
}

void run(const std::string& label, const TriangleMesh& mesh, int num_sources, int reps) {
  const int nv = mesh.num_vertices();
  const Clock::time_point setup = Clock::now();
  IchGeodesicSolver solver(mesh);
  const double ich_setup = seconds_since(setup);
  CgalMesh cgal_mesh = to_cgal(mesh);

  std::vector<double> ich_times, cgal_times, windows;
  double worst = 0;
  GeodesicResult result;
  std::vector<double> reference(nv);
  for (int k = 0; k < num_sources; ++k) {
    const int source = static_cast<int>((static_cast<long long>(k) * 7919 + 11) % nv);
    solver.compute(source, {}, result);  // warm-up
    std::vector<double> ich_rep, cgal_rep;
    for (int r = 0; r < reps; ++r) {
      const Clock::time_point start = Clock::now();
      solver.compute(source, {}, result);
      ich_rep.push_back(seconds_since(start));
    }
    windows.push_back(static_cast<double>(solver.statistics().windows_created));
    for (int r = 0; r < reps; ++r) {
      const Clock::time_point start = Clock::now();
      ShortestPath shortest(cgal_mesh);
      shortest.add_source_point(CgalMesh::Vertex_index(source));
      shortest.build_sequence_tree();
      for (int v = 0; v < nv; ++v)
        reference[v] = shortest.shortest_distance_to_source_points(CgalMesh::Vertex_index(v)).first;
      cgal_rep.push_back(seconds_since(start));
    }
    for (int v = 0; v < nv; ++v)
      if (reference[v] >= 0)
        worst = std::max(worst, std::abs(result.distance[v] - reference[v]) / std::max(reference[v], 1e-12));
    ich_times.push_back(median(ich_rep));
    cgal_times.push_back(median(cgal_rep));
  }
  const double ich_ms = 1e3 * median(ich_times), cgal_ms = 1e3 * median(cgal_times);
  const nlohmann::json line = {{"benchmark", "ich_geodesic_full"},
                               {"mesh", label},
                               {"vertices", nv},
                               {"faces", mesh.num_faces()},
                               {"sources", num_sources},
                               {"reps", reps},
                               {"ich_median_ms", ich_ms},
                               {"cgal_median_ms", cgal_ms},
                               {"cgal_over_ich", cgal_ms / ich_ms},
                               {"ich_setup_ms", 1e3 * ich_setup},
                               {"ich_windows_median", median(windows)},
                               {"max_rel_diff_vs_cgal", worst}};
  std::cout << line.dump() << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string path;
    int num_sources = 5, reps = 3;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--sources" && i + 1 < argc)
        num_sources = std::max(1, std::atoi(argv[++i]));
      else if (arg == "--reps" && i + 1 < argc)
        reps = std::max(1, std::atoi(argv[++i]));
      else
        path = arg;
    }
    if (path.empty()) path = default_mesh();
    const TriangleMesh mesh = load_mesh(path).working;
    const std::string name = std::filesystem::path(path).filename().string();
    run(name, mesh, num_sources, reps);
    const TriangleMesh twice = loop_subdivide(loop_subdivide(mesh).mesh).mesh;
    run(name + " (2x Loop)", twice, num_sources, reps);
  } catch (const std::exception& e) {
    std::cerr << "bench_ich: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
