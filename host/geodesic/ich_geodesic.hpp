#pragma once
// Exact discrete geodesics from one source vertex: the ICH algorithm of Xin and
// Wang 2009 ("Improving Chen and Han's algorithm on the discrete geodesic
// problem"), with a maximum distance at which propagation stops.

#include <cstdint>
#include <limits>
#include <vector>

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

// Work counters of the last compute(), for benchmarks and diagnostics.
struct IchStatistics {
  std::int64_t windows_created = 0;     // windows pushed on the queue
  std::int64_t windows_propagated = 0;  // windows popped and unfolded into a face
  std::int64_t pseudo_sources = 0;      // saddle/boundary vertices that emitted windows
  std::int64_t max_queue_size = 0;      // largest number of queued windows and events
};

// Reusable solver: keeps its window queues and per-edge buffers across
// sources, so computing one patch per vertex allocates once.
class IchGeodesicSolver {
 public:
  explicit IchGeodesicSolver(const TriangleMesh& mesh);
  // The same with the mesh's topology (build_topology(mesh)) shared rather
  // than built again; `mesh` and `topology` must outlive the solver.
  IchGeodesicSolver(const TriangleMesh& mesh, const MeshTopology& topology);
  ~IchGeodesicSolver();
  IchGeodesicSolver(const IchGeodesicSolver&) = delete;
  IchGeodesicSolver& operator=(const IchGeodesicSolver&) = delete;

  // Fills `result` for `source` (throws patchseg::Error on an out-of-range source).
  void compute(int source, const GeodesicOptions& options, GeodesicResult& result);

  // Traces the geodesic from the source of the last compute() to vertex `target`
  // as a polyline of surface points (target first, source last), in mesh
  // coordinates: vertices where the path turns at a pseudo-source, and the
  // points where it crosses edges. Empty when `target` was not reached; throws
  // patchseg::Error when `target` is out of range or compute() never ran.
  std::vector<Eigen::Vector3d> trace_path(int target) const;

  const IchStatistics& statistics() const;

 private:
  struct Impl;
  Impl* impl_;
};

// One-call form of IchGeodesicSolver::compute.
GeodesicResult ich_geodesic(const TriangleMesh& mesh, int source, const GeodesicOptions& options = {});

}  // namespace patchseg
