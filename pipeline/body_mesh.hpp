#pragma once
// The body of a raw mesh: its significant connected components, centred and
// scaled to a unit bounding-box diagonal in double precision, over vertices
// of its own. Scan debris (components far smaller than the largest) and
// vertices in no face stay out of every computation, so neither can starve
// the spectrum, the AGD sources or the patches, and the coordinates' unit
// cannot overflow the geometry (the method is scale-invariant). Whatever is
// left out is labelled afterwards from the nearest point of the body surface
// (carry_to_input).

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "host/mesh/class_probabilities.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg::pipeline {

struct BodyOptions {
  // A connected component is part of the body when its area is at least this
  // share of the largest component's; smaller ones are debris. 0.01 keeps a
  // detached hand or head (a few % of a body's area) and drops scan debris,
  // eyes and teeth (docs/METHOD.md, "The body of a raw mesh").
  double min_component_share = 0.01;
  // More body components than this are no body but pieces (each would add a
  // zero eigenvalue to the spectrum the descriptors are made of).
  int max_components = 16;
};

// What the body is made of, and what was left out of it.
struct BodyCounts {
  int components = 0, vertices = 0, faces = 0;  // of the body
  int debris_components = 0, debris_faces = 0;
  double debris_area_share = 0;  // of the whole surface
  int stray_vertices = 0;        // in no face

  bool complete() const { return debris_components == 0 && stray_vertices == 0; }
};

struct BodyMesh {
  // The body's working faces over its own vertices, in the unit frame of its
  // bounding box (positions frame.to_unit(p)).
  TriangleMesh mesh;
  UnitFrame frame;
  VertexData<int> body_vertex;    // per input vertex: its vertex in `mesh`, or -1
  std::vector<int> input_vertex;  // per body vertex: the input vertex
  // The input triangles whose three corners are body vertices, renumbered
  // (the faces that get their labels from the body's vote), and per input
  // triangle its row there, or -1.
  Triangles vote_faces;
  FaceData<int> vote_face;
  FaceData<int> body_face_vote;  // per face of `mesh`: its row of vote_faces

  BodyCounts counts;
};

// The body of `mesh` (validated; `mesh.path` names it in errors). Throws
// InputError naming the file when the body would be more than
// options.max_components pieces, has zero extent, or when its extent overflows.
BodyMesh extract_body(const ValidatedMesh& mesh, const BodyOptions& options = {});

// What extract_body left out and `fate`, what became of it: "150 debris
// components (450 faces, 0.3% of the area) and 5000 vertices in no face
// <fate>; the body is 1 component of 1500 faces"; empty when nothing was.
std::string describe_left_out(const BodyCounts& counts, std::string_view fate);

struct InputLabels {
  VertexProbabilities probabilities;  // per input vertex; all zero where left unlabelled
  FaceData<int> face_labels;          // per input triangle; 0 where left unlabelled
};

// The labels of the whole input from the body's: body vertices keep their
// probabilities and body.vote_faces their labels; every other vertex takes
// the probabilities at the nearest point of the body surface (barycentric in
// its triangle) and every other face the label of the body face nearest its
// centroid, or, when `label_left_out` is false, none (zero probabilities,
// label 0).
InputLabels carry_to_input(const ValidatedMesh& mesh, const BodyMesh& body,
                           const VertexProbabilities& body_probabilities, const FaceData<int>& vote_face_labels,
                           bool label_left_out);

}  // namespace patchseg::pipeline
