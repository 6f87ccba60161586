#include "host/descriptors/average_geodesic_distance.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <vector>

#include "host/geodesic/ich_geodesic.hpp"

namespace patchseg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Lowers `distance` to the edge-graph distance from `source` where that is smaller.
void relax_from(const TriangleMesh& mesh, const MeshTopology& topology, int source, std::vector<double>& distance) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  distance[source] = 0.0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    for (const int* u = topology.vertex_neighbors.row_begin(v); u != topology.vertex_neighbors.row_end(v); ++u) {
      const double nd = d + (mesh.vertex(*u) - mesh.vertex(v)).norm();
      if (nd < distance[*u]) {
        distance[*u] = nd;
        queue.emplace(nd, *u);
      }
    }
  }
}

std::vector<int> farthest_point_sources(const TriangleMesh& mesh, const MeshTopology& topology,
                                        const VertexData<double>& mass, const std::vector<unsigned char>& valid,
                                        int count) {
  const int nv = mesh.num_vertices();
  // One seed per component: the valid vertex nearest to its area centroid.
  const int nc = topology.num_components;
  std::vector<Eigen::Vector3d> centroid(nc, Eigen::Vector3d::Zero());
  std::vector<double> weight(nc, 0.0);
  for (int v = 0; v < nv; ++v) {
    const int c = topology.vertex_component[v];
    if (c < 0 || !valid[v]) continue;
    centroid[c] += mass[v] * mesh.vertex(v);
    weight[c] += mass[v];
  }
  std::vector<int> seed(nc, -1);
  std::vector<double> seed_distance(nc, kInf);
  for (int v = 0; v < nv; ++v) {
    const int c = topology.vertex_component[v];
    if (c < 0 || !valid[v]) continue;
    const double d = (mesh.vertex(v) - centroid[c] / weight[c]).squaredNorm();
    if (d < seed_distance[c]) {
      seed_distance[c] = d;
      seed[c] = v;
    }
  }
  std::vector<int> sources;
  std::vector<double> distance(nv, kInf);
  for (int c = 0; c < nc; ++c)
    if (seed[c] >= 0) {
      sources.push_back(seed[c]);
      relax_from(mesh, topology, seed[c], distance);
    }
  while (static_cast<int>(sources.size()) < count) {
    int best = -1;
    for (int v = 0; v < nv; ++v)
      if (valid[v] && distance[v] > 0.0 && (best < 0 || distance[v] > distance[best])) best = v;
    if (best < 0) break;
    sources.push_back(best);
    relax_from(mesh, topology, best, distance);
  }
  return sources;
}

}  // namespace

AverageGeodesicDistance average_geodesic_distance(const TriangleMesh& mesh, const AgdOptions& options) {
  const SurfaceGeometry geometry(mesh);
  return average_geodesic_distance(geometry, options);
}

AverageGeodesicDistance average_geodesic_distance(const SurfaceGeometry& geometry, const AgdOptions& options) {
  const TriangleMesh& mesh = geometry.mesh();
  const int nv = mesh.num_vertices();
  const MeshTopology& topology = geometry.topology();
  const LaplaceBeltrami& lb = geometry.laplace_beltrami(options.mass_options);
  std::vector<unsigned char> valid(nv);
  for (int v = 0; v < nv; ++v) valid[v] = !lb.unsupported[v];
  const int num_valid = static_cast<int>(std::count(valid.begin(), valid.end(), 1));

  AverageGeodesicDistance agd;
  agd.distance = VertexData<double>(nv, 0.0);
  if (num_valid == 0) return agd;
  const bool exact = options.num_sources <= 0 || options.num_sources >= num_valid;
  if (exact) {
    for (int v = 0; v < nv; ++v)
      if (valid[v]) agd.sources.push_back(v);
  } else {
    agd.sources = farthest_point_sources(mesh, topology, lb.mass, valid, options.num_sources);
  }
  const int ns = static_cast<int>(agd.sources.size());
  GeodesicOptions geodesic_options;

  if (exact) {
    // Every vertex is a source: AGD(v) = sum_u m_u d(v, u) / A_c from v's own run,
    // so nothing of size #V^2 is stored.
    agd.cell_area.assign(ns, 0.0);
#pragma omp parallel
    {
      std::unique_ptr<IchGeodesicSolver> solver;
      GeodesicResult result;
#pragma omp for schedule(dynamic, 1)
      for (int k = 0; k < ns; ++k) {
        if (!solver) solver = std::make_unique<IchGeodesicSolver>(mesh, topology);
        const int s = agd.sources[k];
        solver->compute(s, geodesic_options, result);
        double sum = 0.0, weight = 0.0;
        for (int u = 0; u < nv; ++u)
          if (valid[u] && std::isfinite(result.distance[u])) {
            sum += lb.mass[u] * result.distance[u];
            weight += lb.mass[u];
          }
        agd.distance[s] = sum / weight;
        agd.cell_area[k] = lb.mass[s];
      }
    }
    return agd;
  }

  // Exact geodesic distances from every source (one solver per thread).
  std::vector<std::vector<float>> dist(ns);
#pragma omp parallel
  {
    std::unique_ptr<IchGeodesicSolver> solver;
    GeodesicResult result;
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < ns; ++k) {
      if (!solver) solver = std::make_unique<IchGeodesicSolver>(mesh, topology);
      solver->compute(agd.sources[k], geodesic_options, result);
      dist[k].assign(result.distance.begin(), result.distance.end());
    }
  }

  // Quadrature weights: the mass of each source's geodesic Voronoi cell.
  agd.cell_area.assign(ns, 0.0);
  for (int u = 0; u < nv; ++u) {
    if (!valid[u]) continue;
    int best = -1;
    for (int k = 0; k < ns; ++k)
      if (std::isfinite(dist[k][u]) && (best < 0 || dist[k][u] < dist[best][u])) best = k;
    if (best >= 0) agd.cell_area[best] += lb.mass[u];
  }

#pragma omp parallel for schedule(static)
  for (int v = 0; v < nv; ++v) {
    if (!valid[v]) continue;
    double sum = 0.0, weight = 0.0;
    for (int k = 0; k < ns; ++k) {
      const double d = dist[k][v];
      if (!std::isfinite(d)) continue;  // another component
      sum += agd.cell_area[k] * d;
      weight += agd.cell_area[k];
    }
    agd.distance[v] = weight > 0.0 ? sum / weight : 0.0;
  }
  return agd;
}

}  // namespace patchseg
