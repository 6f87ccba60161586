#pragma once
// One dataset entry read from disk: the validated mesh with its ground truth
// per input triangle and per vertex, whatever element the file labels.

#include "host/dataset/dataset_index.hpp"
#include "host/dataset/label_transfer.hpp"
#include "host/mesh/mesh_validation.hpp"

namespace patchseg {

struct LabeledMesh {
  DatasetEntry entry;
  ValidatedMesh mesh;
  // Labels 1..8 for every triangle of mesh.input (a file polygon's label goes to
  // each of its fan triangles); 0 where allow_unlabelled let the file say so.
  FaceData<int> face_labels;
  // Labels 1..8 for every vertex (input and working meshes share vertices);
  // 0 for a vertex of unlabelled faces alone.
  VertexData<int> vertex_labels;
  // Faces of the file as written (polygons before fan-splitting); per-face
  // label files have this many lines.
  int num_file_faces = 0;
  // The element the label file labels (kAuto resolved).
  LabelKind source_kind = LabelKind::kFace;
};

struct LabelTransferOptions {
  // How per-edge labels (MeshCNN layout) become per-vertex labels. The default
  // reproduces the face ground truth best through the evaluation vote
  // (docs/METHOD.md, "Datasets and ground truth").
  VertexLabelRule vertex_rule = VertexLabelRule::kFaceAreaMajority;
  // Face label files may mark faces kUnlabelled (0: debris of a scan, scored
  // nowhere; vertices of such faces alone are unlabelled too). Off, a 0 is an
  // error, as it is in every other file.
  bool allow_unlabelled = false;
};

// Reads the mesh and its labels and derives the other element's labels:
//   edge labels   -> faces by face_labels_from_edge_labels, vertices by options.vertex_rule
//   face labels   -> vertices by vertex_labels_from_face_labels
//   vertex labels -> faces by face_labels_from_vertex_labels
// A kAuto file is per vertex when its line count is the vertex count, per face
// when it is the file's face count. Throws InputError naming the file when the
// mesh cannot be read, a label file is malformed, its line count matches no
// element count (or both, for kAuto: choose with a LabelKind override).
LabeledMesh load_labeled_mesh(const DatasetEntry& entry, const LabelTransferOptions& options = {});

}  // namespace patchseg
