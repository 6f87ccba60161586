#pragma once
// Ground-truth labels moved between element kinds: the benchmark ships labels
// per edge (MeshCNN release) or per face (Maron et al. 2017), the network is
// trained and scored per vertex and per face. Every rule is deterministic; the
// rules are motivated in docs/METHOD.md, "Datasets and ground truth".
//
// All labels are 1..8. Arguments:
//   mesh         the mesh the labels belong to (#V vertices, #F triangles)
//   topology     build_topology(mesh): edges in MeshCNN order
//   edge_labels  #E hard labels, indexed like topology.edges
//   edge_scores  #E soft labels (8 scores each), or empty when not available

#include "host/dataset/label_file.hpp"
#include "host/mesh/mesh_topology.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

// Per face: the label that at least two of its three edges share; where all
// three differ, the label with the largest summed soft score over its three
// edges (with no soft scores, or on an exact tie, the label of the longest of
// the three edges, then the smallest label).
FaceData<int> face_labels_from_edge_labels(const TriangleMesh& mesh, const MeshTopology& topology,
                                           const EdgeData<int>& edge_labels, const EdgeData<SoftLabel>& edge_scores);

enum class VertexLabelRule {
  // Majority of the incident edges' labels, each edge weighted by its length;
  // ties by the summed soft score of the incident edges, then the smallest label.
  kEdgeLengthMajority,
  // Majority of the incident faces' labels (as derived by
  // face_labels_from_edge_labels), each face weighted by its area; ties by the
  // number of faces, then the smallest label.
  kFaceAreaMajority,
};

std::string to_string(VertexLabelRule rule);
// "edge-length" or "face-area"; throws patchseg::Error otherwise.
VertexLabelRule parse_vertex_label_rule(const std::string& name);

// Per vertex, from per-edge labels by `rule`. Vertices without incident edges
// take the label of the nearest (Euclidean) labelled vertex.
VertexData<int> vertex_labels_from_edge_labels(const TriangleMesh& mesh, const MeshTopology& topology,
                                               const EdgeData<int>& edge_labels, const EdgeData<SoftLabel>& edge_scores,
                                               VertexLabelRule rule);

// Per vertex: the label covering the largest area among its incident faces
// (ties by the number of faces, then the smallest label). Faces labelled
// kUnlabelled (0) do not vote, and a vertex of such faces alone stays
// kUnlabelled. Vertices without faces take the label of the nearest
// (Euclidean) labelled vertex.
VertexData<int> vertex_labels_from_face_labels(const TriangleMesh& mesh, const FaceData<int>& face_labels);

// Per face: the label held by two or three of its corners; where all three
// differ, the label of the corner with the largest interior angle (then the
// first corner). Deterministic, unlike the evaluation vote (host/eval/face_vote.hpp),
// which follows the paper's random pick.
FaceData<int> face_labels_from_vertex_labels(const TriangleMesh& mesh, const VertexData<int>& vertex_labels);

// Per face of `target`, a resampling of the surface of `source` (a
// remeshing): the label of the source face whose centroid is nearest its
// centroid (ties: the smaller index). Brute force, #F_source x #F_target
// distances, meant for benchmark-sized meshes.
FaceData<int> face_labels_by_nearest_face(const TriangleMesh& source, const FaceData<int>& source_labels,
                                          const TriangleMesh& target);

}  // namespace patchseg
