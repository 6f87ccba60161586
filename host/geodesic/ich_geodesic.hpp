#pragma once
// Exact discrete geodesics from one source vertex: the ICH algorithm of Xin and
// Wang 2009 ("Improving Chen and Han's algorithm on the discrete geodesic
// problem"), with a maximum distance at which propagation stops.

#include <limits>

#include "host/mesh/mesh_topology.hpp"

namespace patchseg {

struct GeodesicOptions {
  // Propagation stops past this geodesic distance, in mesh units; vertices
  // farther away are reported as not reached.
  double max_distance = std::numeric_limits<double>::infinity();
};

struct GeodesicResult {
  int source = -1;
  // Geodesic distance from the source, in mesh units; +inf where not reached.
  VertexData<double> distance;
  // Direction of each reached vertex's geodesic at the source, as an angle in
  // radians in [0, total_angle) measured in the source's unfolded tangent
  // plane: 0 along the first edge of the source's first incident face (lowest
  // face index, the edge from the source to that face's next corner), growing
  // counter-clockwise through the incident faces' corner angles. NaN where not
  // reached and at the source itself.
  VertexData<double> source_angle;
  // Sum of the corner angles at the source (2 pi on flat interior vertices).
  double total_angle = 0.0;
};

// Reusable solver: keeps its window queues and per-edge buffers across
// sources, so computing one patch per vertex allocates once.
class IchGeodesicSolver {
 public:
  explicit IchGeodesicSolver(const TriangleMesh& mesh);
  ~IchGeodesicSolver();
  IchGeodesicSolver(const IchGeodesicSolver&) = delete;
  IchGeodesicSolver& operator=(const IchGeodesicSolver&) = delete;

  // Fills `result` for `source` (throws patchseg::Error on an out-of-range source).
  void compute(int source, const GeodesicOptions& options, GeodesicResult& result);

  // Traces the geodesic from the source of the last compute() to vertex `target`
  // as a polyline of surface points (target first, source last).
  std::vector<Eigen::Vector3d> trace_path(int target) const;

 private:
  struct Impl;
  Impl* impl_;
};

// One-call form of IchGeodesicSolver::compute.
GeodesicResult ich_geodesic(const TriangleMesh& mesh, int source,
                            const GeodesicOptions& options = {});

}  // namespace patchseg
