// What the surface-mapping step does on real meshes, per mesh and patch
// radius divisor m: fraction of disk patches, how often harmonic maps fold
// with cotangent and with intrinsic Delaunay weights, how many grid cells stay
// empty. One JSON line per (mesh, m). Not a speed benchmark.
//
//   patch_statistics [MESH...] [--m 1000 50] [--count 3]

#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "benchmarks/host/patch/bench_support.hpp"
#include "host/grid_maps/patch_grid_builder.hpp"
#include "host/mesh/mesh_validation.hpp"

using namespace patchseg;

int main(int argc, char** argv) {
  CLI::App app{"Disk, fold and empty-cell statistics of the patch maps"};
  std::vector<std::string> paths;
  std::vector<double> ms{1000.0, 50.0};
  std::size_t count = 3;
  app.add_option("meshes", paths, "Meshes (default: the first --count .obj of human_seg/train)");
  app.add_option("--m", ms, "Patch radius divisors")->capture_default_str();
  app.add_option("--count", count, "Number of default meshes")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    if (paths.empty()) paths = bench::default_mesh_paths(count);
    if (paths.empty()) throw Error("no meshes (pass paths or provide the shared data)");
    for (const std::string& path : paths) {
      const TriangleMesh mesh = load_mesh(path).working;
      const SurfaceGeometry geometry(mesh);
      const MeshTopology& topology = geometry.topology();
      const FlowField flow = bench::agd_flow(geometry);
      for (double m : ms) {
        PatchGridOptions options;
        options.patch.area_divisor = m;
        const int n = mesh.num_vertices();
        // Per vertex: disk?, folds of each weighting (-1: not a disk), polar?, covered cells.
        std::vector<int> disk(n, 0), cot_folds(n, -1), idt_folds(n, -1), idt_folds_orig(n, -1), polar(n, 0),
            covered(n, 0), inside(n, 0), solved(n, 0);
        const int r = options.grid.resolution;
#pragma omp parallel
        {
          PatchGridBuilder builder(mesh, topology, flow, options);
          GridMaps grid = make_empty_grid_maps(1, r);
          PlanarMap map;
#pragma omp for schedule(dynamic, 8)
          for (int v = 0; v < n; ++v) {
            if (topology.vertex_faces.row_size(v) == 0) continue;
            const PatchGridRecord rec = builder.build(v, grid.cell_vertices, grid.cell_weights);
            disk[v] = rec.disk;
            polar[v] = rec.kind == PatchMapKind::kPolar;
            covered[v] = rec.covered_cells;
            inside[v] = rec.inside_vertices;
            if (!rec.disk) continue;
            HarmonicMapOptions cot;
            cot.weights = HarmonicWeights::kCotangent;
            if (harmonic_map(builder.patch().mesh, builder.topology().loops[0], 0, cot, map))
              cot_folds[v] = map.flipped_faces;
            HarmonicMapOptions idt;
            idt.weights = HarmonicWeights::kIntrinsicDelaunay;
            if (harmonic_map(builder.patch().mesh, builder.topology().loops[0], 0, idt, map)) {
              idt_folds[v] = map.flipped_faces;
              idt_folds_orig[v] = count_flipped_faces(map.uv, builder.patch().mesh.faces);
            }
          }
        }
        long long disks = 0, polars = 0, cells = 0, cot_bad = 0, idt_bad = 0, idt_orig_bad = 0, cot_n = 0, idt_n = 0,
                  grids = 0, inside_sum = 0;
        for (int v = 0; v < n; ++v) {
          if (topology.vertex_faces.row_size(v) == 0) continue;
          ++grids;
          disks += disk[v];
          polars += polar[v];
          cells += covered[v];
          inside_sum += inside[v];
          if (cot_folds[v] >= 0) ++cot_n, cot_bad += cot_folds[v] > 0;
          if (idt_folds[v] >= 0) ++idt_n, idt_bad += idt_folds[v] > 0, idt_orig_bad += idt_folds_orig[v] > 0;
        }
        const nlohmann::json line = {
            {"mesh", path},
            {"vertices", n},
            {"m", m},
            {"mean_inside_vertices", double(inside_sum) / grids},
            {"disk_fraction", double(disks) / grids},
            {"polar_fraction", double(polars) / grids},
            {"disk_patches", disks},
            {"cotangent_folded_fraction", cot_n ? double(cot_bad) / cot_n : 0.0},
            {"intrinsic_folded_fraction", idt_n ? double(idt_bad) / idt_n : 0.0},
            {"intrinsic_folded_on_mesh_faces_fraction", idt_n ? double(idt_orig_bad) / idt_n : 0.0},
            {"empty_cell_fraction", 1.0 - double(cells) / (double(grids) * r * r)}};
        std::cout << line.dump() << std::endl;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "patch_statistics: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
