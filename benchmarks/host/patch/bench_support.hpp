#pragma once
// Shared pieces of the patch benchmarks: the default mesh, medians, and the
// AGD-driven flow field every grid is aligned to.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "benchmarks/bench_median.hpp"
#include "host/core/error.hpp"
#include "host/descriptors/average_geodesic_distance.hpp"
#include "host/geometry/surface_geometry.hpp"
#include "host/grid_maps/flow_field.hpp"

namespace patchseg::bench {

// The first .obj (by name) of the shared human_seg training set.
inline std::string default_mesh_path() {
  const std::filesystem::path dir = std::filesystem::path(PATCHSEG_SHARED_DATA) / "human_seg" / "train";
  std::vector<std::string> objs;
  if (std::filesystem::is_directory(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.path().extension() == ".obj") objs.push_back(entry.path().string());
  if (objs.empty()) throw InputError(dir.string(), "no .obj meshes (pass a mesh path)");
  std::sort(objs.begin(), objs.end());
  return objs.front();
}

// The first `count` .obj files (by name) of the shared human_seg training set.
inline std::vector<std::string> default_mesh_paths(std::size_t count) {
  const std::filesystem::path dir = std::filesystem::path(PATCHSEG_SHARED_DATA) / "human_seg" / "train";
  std::vector<std::string> objs;
  if (std::filesystem::is_directory(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.path().extension() == ".obj") objs.push_back(entry.path().string());
  std::sort(objs.begin(), objs.end());
  if (objs.size() > count) objs.resize(count);
  return objs;
}

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The default flow field: sources and sinks from the AGD (host/descriptors).
inline FlowField agd_flow(const SurfaceGeometry& geometry) {
  return compute_flow_field(geometry, average_geodesic_distance(geometry).distance);
}

}  // namespace patchseg::bench
