#pragma once
// Turns a polygon soup into a validated triangle mesh. Each problem is fatal,
// repaired or a warning, as tabulated in docs/MESH_VALIDATION.md.

#include <string>
#include <vector>

#include "host/mesh/mesh_reader.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

enum class MeshProblem {
  kEmpty,                    // fatal: no vertices or no faces
  kNonFiniteCoordinate,      // fatal: NaN or Inf
  kIndexOutOfRange,          // fatal: a face names a vertex that does not exist
  kPolygonTriangulated,      // repaired: a face of more than 3 vertices was fan-split
  kRepeatedVertexInFace,     // repaired: face dropped from the working mesh
  kZeroAreaFace,             // warning: kept, geometry code guards against it
  kDuplicateFace,            // repaired: later copies dropped from the working mesh
  kNonManifoldEdge,          // repaired: faces past the first two on the edge dropped
  kNonManifoldVertex,        // warning
  kIsolatedVertex,           // warning: left out of the body, labelled from the nearest body point
  kSeveralComponents,        // warning: the large ones are the body, the rest debris
  kOpenBoundary,             // warning
  kInconsistentOrientation,  // repaired: faces flipped to agree with their neighbours
  kInvertedOrientation,      // repaired: component flipped so its normals face outward
};

enum class Severity { kFatal, kRepaired, kWarning };

struct MeshIssue {
  MeshProblem problem;
  Severity severity;
  int count = 0;       // number of affected elements
  std::string detail;  // human-readable, names the first few elements
};

struct ValidatedMesh {
  std::string path;
  // The file's triangles in file order (polygons fan-split), as written.
  TriangleMesh input;
  // For each input triangle, the index of the file's face it came from.
  FaceData<int> input_face_polygon;
  // The mesh every algorithm runs on: same vertices as `input`, faces dropped
  // or re-oriented as the repairs say.
  TriangleMesh working;
  // For each working face, its input triangle.
  FaceData<int> working_to_input_face;
  std::vector<MeshIssue> issues;

  bool has(MeshProblem problem) const;
};

std::string to_string(MeshProblem problem);
std::string to_string(Severity severity);
// "warning: open boundary: 12 boundary edges in 1 loops": one line of a report.
std::string describe(const MeshIssue& issue);

// Validates and repairs `soup` read from `path`; throws InputError naming the
// file and every fatal problem.
ValidatedMesh validate_mesh(const PolygonSoup& soup, const std::string& path);

// read_polygon_soup followed by validate_mesh.
ValidatedMesh load_mesh(const std::string& path);

}  // namespace patchseg
