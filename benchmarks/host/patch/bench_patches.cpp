// Speed of the whole surface-mapping step (patches, maps, alignment, grids
// for every vertex) on a human mesh refined by Loop subdivision, beside its
// peers in the same run: the geodesics alone (the lower bound, at the
// builder's first reach), cotangent
// weights instead of intrinsic Delaunay, and one thread. JSON lines, medians.
//
//   bench_patches [MESH] [--subdivisions 2] [--m 1000] [--reps 3]

#include <omp.h>
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include <algorithm>

#include "benchmarks/host/patch/bench_support.hpp"
#include "host/grid_maps/patch_grid_builder.hpp"
#include "host/mesh/loop_subdivision.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_validation.hpp"

using namespace patchseg;

namespace {

nlohmann::json summarize(const PatchGridReport& report, int resolution) {
  long long disks = 0, harmonic = 0, polar = 0, flipped = 0, tried = 0, covered = 0, grids = 0, retried = 0;
  for (const PatchGridRecord& r : report.records) {
    if (r.kind == PatchMapKind::kNone) continue;
    ++grids;
    disks += r.disk;
    harmonic += r.kind == PatchMapKind::kHarmonic;
    polar += r.kind == PatchMapKind::kPolar;
    if (r.harmonic_flips >= 0) {
      ++tried;
      flipped += r.harmonic_flips > 0;
    }
    covered += r.covered_cells;
    retried += r.geodesics_retried;
  }
  const double cells = static_cast<double>(grids) * resolution * resolution;
  return {{"grids", grids},
          {"disk_fraction", grids ? double(disks) / grids : 0.0},
          {"harmonic_fraction", grids ? double(harmonic) / grids : 0.0},
          {"polar_fraction", grids ? double(polar) / grids : 0.0},
          {"harmonic_folded_fraction", tried ? double(flipped) / tried : 0.0},
          {"empty_cell_fraction", cells > 0 ? 1.0 - covered / cells : 0.0},
          {"geodesics_retried_fraction", grids ? double(retried) / grids : 0.0}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Speed of patches, maps and grids for a whole mesh"};
  std::string path;
  int subdivisions = 2, reps = 3;
  double m = PatchOptions{}.area_divisor;
  app.add_option("mesh", path, "Mesh (default: first .obj of human_seg/train)");
  app.add_option("--subdivisions", subdivisions, "Loop subdivisions applied first")->capture_default_str();
  app.add_option("--m", m, "Patch radius divisor")->capture_default_str();
  app.add_option("--reps", reps, "Timed repetitions (after one warm-up)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    if (path.empty()) path = bench::default_mesh_path();
    TriangleMesh mesh = load_mesh(path).working;
    for (int i = 0; i < subdivisions; ++i) mesh = loop_subdivide(mesh).mesh;
    const SurfaceGeometry geometry(mesh);
    const MeshTopology& topology = geometry.topology();
    auto start = std::chrono::steady_clock::now();
    const FlowField flow = bench::agd_flow(geometry);
    const double flow_s = bench::seconds_since(start);
    const int threads = omp_get_max_threads();
    nlohmann::json base = {{"mesh", path},
                           {"subdivisions", subdivisions},
                           {"vertices", mesh.num_vertices()},
                           {"faces", mesh.num_faces()},
                           {"m", m}};
    {
      nlohmann::json line = base;
      line["bench"] = "agd_and_flow_field";
      line["seconds"] = flow_s;
      line["threads"] = threads;
      std::cout << line.dump() << std::endl;
    }

    PatchGridOptions options;
    options.patch.area_divisor = m;

    // The peer that bounds everything from below: the patch geodesics alone.
    auto geodesics_only = [&] {
      const double radius = patch_radius(total_area(mesh), options.patch);
      const double full = patch_geodesic_reach(mesh, topology, radius);
#pragma omp parallel
      {
        IchGeodesicSolver solver(mesh);
        GeodesicResult result;
        GeodesicOptions g;
#pragma omp for schedule(dynamic, 16)
        for (int v = 0; v < mesh.num_vertices(); ++v) {
          // The builder's first reach (its retries are not repeated here).
          double longest = 0.0;
          for (const int* w = topology.vertex_neighbors.row_begin(v); w != topology.vertex_neighbors.row_end(v); ++w)
            longest = std::max(longest, (mesh.vertex(*w) - mesh.vertex(v)).norm());
          g.max_distance = std::min(full, radius + options.first_reach_edges * longest);
          solver.compute(v, g, result);
        }
      }
    };
    auto time_it = [&](const std::string& name, int nthreads, auto&& run) {
      omp_set_num_threads(nthreads);
      run();  // warm-up
      std::vector<double> times;
      for (int i = 0; i < reps; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        run();
        times.push_back(bench::seconds_since(t0));
      }
      omp_set_num_threads(threads);
      nlohmann::json line = base;
      line["bench"] = name;
      line["threads"] = nthreads;
      line["reps"] = reps;
      line["median_s"] = bench::median(times);
      line["min_s"] = *std::min_element(times.begin(), times.end());
      line["per_vertex_us"] = 1e6 * bench::median(times) / mesh.num_vertices();
      return line;
    };

    PatchGridReport report;
    nlohmann::json main_line =
        time_it("grid_maps_default", threads, [&] { compute_grid_maps(mesh, topology, flow, options, &report); });
    main_line["stats"] = summarize(report, options.grid.resolution);
    std::cout << main_line.dump() << std::endl;

    std::cout << time_it("patch_geodesics_only", threads, geodesics_only).dump() << std::endl;

    PatchGridOptions cot = options;
    cot.harmonic.weights = HarmonicWeights::kCotangent;
    PatchGridReport cot_report;
    nlohmann::json cot_line =
        time_it("grid_maps_cotangent", threads, [&] { compute_grid_maps(mesh, topology, flow, cot, &cot_report); });
    cot_line["stats"] = summarize(cot_report, cot.grid.resolution);
    std::cout << cot_line.dump() << std::endl;

    PatchGridOptions idt = options;
    idt.harmonic.weights = HarmonicWeights::kIntrinsicDelaunay;
    PatchGridReport idt_report;
    nlohmann::json idt_line = time_it("grid_maps_intrinsic_delaunay", threads,
                                      [&] { compute_grid_maps(mesh, topology, flow, idt, &idt_report); });
    idt_line["stats"] = summarize(idt_report, idt.grid.resolution);
    std::cout << idt_line.dump() << std::endl;

    if (threads > 1)
      std::cout << time_it("grid_maps_default", 1, [&] { compute_grid_maps(mesh, topology, flow, options); }).dump()
                << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "bench_patches: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
