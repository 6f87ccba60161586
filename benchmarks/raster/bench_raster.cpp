// Speed of the grid rasterizer (kernels/raster/raster_grid.cl) on one mesh's
// real grid maps and descriptors, beside its plain C++ reference
// (host/raster/reference_raster.cpp) in the same run. Two uses are timed:
//   mesh   every vertex's grid at once, maps uploaded and grids read back
//          (what `segment` does per chunk);
//   batch  mini-batches of grids drawn at random, rasterized into a device
//          buffer with the descriptors already there (what `train` does).
//   cells  every vertex's grid cells found in its mapped patch (the
//          barycentric step): on the host (rasterize_grid_cells, OpenMP over
//          the patches, as `preprocess` and `segment` do) then uploaded and
//          interpolated on the device, beside the device doing both in two
//          kernels (host/grid_maps/cl_grid_cells.hpp) from the uploaded
//          patches; the output stays on the device in both.
// JSON lines on stdout, medians of the repetitions:
//   {"bench": "raster", "path": "opencl", "mode": "mesh", "median_s": ..., "values_per_s": ...}
//
//   bench_raster [MESH] [--features SWCA] [--m 50] [--batch 64] [--reps 5] [--device SPEC]

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "benchmarks/bench_median.hpp"
#include "benchmarks/host/patch/bench_support.hpp"
#include "host/cl/buffer.hpp"
#include "host/cl/device_context.hpp"
#include "host/core/error.hpp"
#include "host/grid_maps/cl_grid_cells.hpp"
#include "host/grid_maps/patch_grid_builder.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "host/raster/cl_raster.hpp"
#include "host/raster/reference_raster.hpp"
#include "pipeline/mesh_inputs.hpp"
#include "tools/kernel_choice_options.hpp"
#include "tools/runtime_settings.hpp"

using namespace patchseg;
using namespace patchseg::pipeline;

namespace {

// The grid maps of `ids` (grids of `all`), in that order.
GridMaps select_grids(const GridMaps& all, const std::vector<int>& ids) {
  GridMaps maps;
  maps.resolution = all.resolution;
  maps.num_grids = static_cast<int>(ids.size());
  const std::size_t cells = all.cells_per_grid() * 3;
  for (const int id : ids) {
    const auto first = static_cast<std::ptrdiff_t>(id * cells);
    const auto last = first + static_cast<std::ptrdiff_t>(cells);
    maps.cell_vertices.insert(maps.cell_vertices.end(), all.cell_vertices.begin() + first,
                              all.cell_vertices.begin() + last);
    maps.cell_weights.insert(maps.cell_weights.end(), all.cell_weights.begin() + first,
                             all.cell_weights.begin() + last);
    maps.center_vertex.push_back(all.center_vertex[id]);
  }
  return maps;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Grid rasterizer speed: OpenCL beside the C++ reference"};
  std::string path, features = "SWCA", device_spec;
  double m = 50.0;
  int batch = 64, reps = 5;
  app.add_option("mesh", path, "Mesh (default: the first human_seg training mesh)");
  app.add_option("--features", features, "Descriptor feature set (the channels)")->capture_default_str();
  app.add_option("--m", m, "Patch radius divisor")->capture_default_str();
  app.add_option("--batch", batch, "Grids per mini-batch")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--reps", reps, "Timed repetitions (after one warm-up)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--device", device_spec, "OpenCL device (see patchseg devices)");
  patchseg::tools::RuntimeSettings settings;
  try {
    settings = patchseg::tools::read_runtime_settings();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  patchseg::tools::add_kernel_choice_options(app, settings);
  CLI11_PARSE(app, argc, argv);
  try {
    patchseg::tools::apply_runtime_settings(settings);
    if (path.empty()) path = bench::default_mesh_path();
    const TriangleMesh mesh = load_mesh(path).working;
    MeshInputOptions options;
    options.descriptors.feature_set = features;
    options.grids.patch.area_divisor = m;
    const MeshInputBuilder builder(mesh, options);
    MeshInputs inputs;
    inputs.grids = builder.grids(0, mesh.num_vertices());
    inputs.descriptors = builder.descriptors();
    const GridMaps& maps = inputs.grids;
    const auto& descriptors = inputs.descriptors.values;
    const int channels = inputs.descriptors.num_channels();
    // Every vertex's mapped patch, kept for the cells mode.
    std::vector<PlanarMap> patch_maps(static_cast<std::size_t>(mesh.num_vertices()));
    std::vector<VertexData<int>> patch_vertices(patch_maps.size());
    {
      PatchGridBuilder patches(builder.mesh(), builder.topology(), builder.flow(), options.grids);
      std::vector<std::int32_t> cell_vertices(maps.cells_per_grid() * 3);
      std::vector<float> cell_weights(cell_vertices.size());
      for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (builder.topology().vertex_faces.row_size(v) == 0) continue;
        patches.build(v, cell_vertices, cell_weights);
        patch_maps[v] = patches.map();
        patch_vertices[v] = patches.patch().mesh_vertex;
      }
    }
    const std::span<const float> values(descriptors.data(), static_cast<std::size_t>(descriptors.size()));

    patchseg::cl::DeviceContext context =
        patchseg::cl::DeviceContext::from_options(settings.device_options(device_spec));
    ClRasterizer rasterizer(context);
    const nlohmann::json base = {{"bench", "raster"},
                                 {"mesh", path},
                                 {"vertices", mesh.num_vertices()},
                                 {"channels", channels},
                                 {"resolution", maps.resolution},
                                 {"device", context.info().name},
                                 {"reps", reps}};
    auto report = [&](const std::string& path_name, const std::string& mode, std::size_t grids, auto&& run) {
      run();  // warm-up (and, on the device, the kernel build)
      std::vector<double> times;
      for (int i = 0; i < reps; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        run();
        times.push_back(bench::seconds_since(t0));
      }
      nlohmann::json line = base;
      line["path"] = path_name;
      line["mode"] = mode;
      line["grids"] = grids;
      line["median_s"] = bench::median(times);
      line["min_s"] = *std::min_element(times.begin(), times.end());
      line["values_per_s"] = static_cast<double>(grids) * channels * maps.cells_per_grid() / bench::median(times);
      std::cout << line.dump() << std::endl;
    };

    std::vector<float> out;
    const auto all = static_cast<std::size_t>(maps.num_grids);
    report("opencl", "mesh", all, [&] { rasterizer.rasterize(maps, values, channels, out); });
    report("reference", "mesh", all, [&] { out = reference_raster(maps, values, channels); });

    // The same random batches for both paths.
    std::mt19937 engine(1);
    std::uniform_int_distribution<int> pick(0, maps.num_grids - 1);
    std::vector<GridMaps> batches;
    for (int b = 0; b < 8; ++b) {
      std::vector<int> ids(static_cast<std::size_t>(batch));
      for (int& id : ids) id = pick(engine);
      batches.push_back(select_grids(maps, ids));
    }
    rasterizer.set_descriptors(values, channels);
    patchseg::cl::Buffer<float> device_out;
    const std::size_t batched = batches.size() * static_cast<std::size_t>(batch);
    report("opencl", "batch", batched, [&] {
      for (const GridMaps& b : batches) rasterizer.rasterize_batch(b, device_out);
      context.finish();
    });
    report("reference", "batch", batched, [&] {
      for (const GridMaps& b : batches) out = reference_raster(b, values, channels);
    });

    GridMaps host_cells = make_empty_grid_maps(maps.num_grids, maps.resolution);
    const std::size_t stride = maps.cells_per_grid() * 3;
    report("host_cells", "cells", all, [&] {
#pragma omp parallel for schedule(dynamic, 16)
      for (int v = 0; v < maps.num_grids; ++v) {
        rasterize_grid_cells(patch_maps[v], patch_vertices[v], options.grids.grid,
                             std::span<std::int32_t>(host_cells.cell_vertices.data() + v * stride, stride),
                             std::span<float>(host_cells.cell_weights.data() + v * stride, stride));
      }
      rasterizer.rasterize_batch(host_cells, device_out);
      context.finish();
    });
    ClGridCells device_cells(context, options.grids.grid);
    report("opencl_cells", "cells", all, [&] {
      MappedPatches patches;
      for (int v = 0; v < maps.num_grids; ++v) patches.append(patch_maps[v], patch_vertices[v]);
      device_cells.rasterize_descriptors(patches, rasterizer, device_out);
      context.finish();
    });
    if (device_cells
            .rasterize([&] {
              MappedPatches patches;
              for (int v = 0; v < maps.num_grids; ++v) patches.append(patch_maps[v], patch_vertices[v]);
              return patches;
            }())
            .cell_vertices != host_cells.cell_vertices) {
      throw Error("the device's grid cells differ from the host's");
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_raster: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
