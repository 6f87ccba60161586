#pragma once
// The flow field phi = grad u that fixes each patch's orientation (paper
// section 3.2, "Alignment"): u solves the cotangent Laplace equation with u = 0
// at source vertices and u = 1 at sink vertices.

#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "host/geometry/surface_geometry.hpp"

namespace patchseg {

enum class FlowRole : std::uint8_t { kFree, kSource, kSink };

struct FlowField {
  VertexData<double> potential;        // u: 0 at sources, 1 at sinks
  FaceData<Eigen::Vector3d> gradient;  // grad u per face, in the face plane, 1 / mesh unit
  VertexData<FlowRole> role;
};

// How sources and sinks are read off an intrinsic scalar field s (by default
// the average geodesic distance, AGD), per connected component so that every
// component gets its own field. Rigid motions and poses leave s, and so the
// choice, unchanged.
struct FlowSourceSinkOptions {
  // Sources: the vertices where s is within source_tolerance * (max - min) of
  // the component's minimum (for AGD, the geodesic centre of the body).
  double source_tolerance = 1e-9;
  // Sinks: the local maxima of s (s(v) >= s of every neighbour) whose
  // normalised value (s - min) / (max - min) is at least sink_min_level (for
  // AGD on a human: the tips of the limbs and the head), so u grows from the
  // torso outward along every limb. The level discards small bumps.
  double sink_min_level = 0.5;
};

// Sources and sinks of `scalar` (#V values) by the rule above. A component on
// which s is constant gets sources only (and a zero field).
VertexData<FlowRole> flow_sources_and_sinks(const TriangleMesh& mesh, const MeshTopology& topology,
                                            const VertexData<double>& scalar,
                                            const FlowSourceSinkOptions& options = {});

// Solves L u = 0 for u with the given roles, L the #V by #V cotangent
// stiffness of the mesh (LaplaceBeltrami::stiffness). In a component without
// both a source and a sink u is 0 (and the gradient zero). Throws
// patchseg::Error when the sizes disagree or the solve fails.
FlowField solve_flow_field(const TriangleMesh& mesh, const MeshTopology& topology,
                           const Eigen::SparseMatrix<double>& stiffness, const VertexData<FlowRole>& role);

// flow_sources_and_sinks followed by solve_flow_field, with the topology and
// the stiffness of geometry.laplace_beltrami(laplacian) (only its corner
// options matter to the stiffness).
FlowField compute_flow_field(const SurfaceGeometry& geometry, const VertexData<double>& scalar,
                             const FlowSourceSinkOptions& options = {}, const LaplaceBeltramiOptions& laplacian = {});

// Gradient of the piecewise-linear function `values` on each face (zero on a
// degenerate face).
FaceData<Eigen::Vector3d> face_gradients(const TriangleMesh& mesh, const VertexData<double>& values);

}  // namespace patchseg
