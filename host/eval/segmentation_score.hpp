#pragma once
// The accuracy of a segmentation (paper Eq. 5) and the figures beside it.
//
// Per mesh i with triangles j of area a_ij, total area A_i and correctly
// labelled set J_i, the area-weighted accuracy is (1 / A_i) sum_{j in J_i} a_ij;
// the dataset's accuracy is its mean over the N meshes:
//
//   ACC = (1/N) sum_i (1/A_i) sum_{j in J_i} a_ij
//
// Beside it: the unweighted face accuracy, the vertex accuracy (when vertices
// were predicted), per-class IoU over face area, and the 8 x 8 confusion matrix.
// Labels are 1..8 (host/dataset/body_part_label.hpp); docs/METHOD.md,
// "Accuracy metric", states every convention.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "host/dataset/body_part_label.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "host/eval/face_vote.hpp"

namespace patchseg {

template <typename T>
using ClassMatrix = std::array<std::array<T, kNumBodyParts>, kNumBodyParts>;
using ClassVector = std::array<double, kNumBodyParts>;

// Row: true label - 1; column: predicted label - 1.
struct ConfusionMatrix {
  // Area as a fraction of the mesh's total area (a mesh's entries sum to 1); in a
  // dataset summary, the sum of its meshes' fractions, so each mesh weighs the same.
  ClassMatrix<double> area{};
  // Number of faces.
  ClassMatrix<long long> faces{};
};

// A prediction for one mesh, in memory: per vertex (with optional confidences
// for the most-confident tie-break), per input triangle, or both (a
// segmentation's own face labels beside its vertex labels).
struct MeshPrediction {
  VertexData<int> vertex_labels;         // #V labels 1..8, or empty
  VertexData<double> vertex_confidence;  // #V, or empty
  FaceData<int> face_labels;             // #F labels 1..8 per input triangle, or empty
};

struct MeshScore {
  std::string name;
  int num_faces = 0;
  int num_vertices = 0;
  double area_accuracy = 0.0;             // Eq. 5, inner term, in [0, 1]
  double face_accuracy = 0.0;             // correct faces / faces
  std::optional<double> vertex_accuracy;  // correct vertices / vertices, vertex predictions only
  int vote_ties = 0;                      // faces whose three vertex labels all differ
  // Share of the mesh's area in predicted islands that touch no part their
  // label may touch (host/eval/part_graph.hpp, the body's part graph).
  double impossible_island_share = 0.0;
  ConfusionMatrix confusion;
  // Per class: intersection area / union area over faces; NaN where the class is
  // neither true nor predicted anywhere on the mesh.
  ClassVector iou{};
};

struct DatasetScore {
  int num_meshes = 0;
  double mean_area_accuracy = 0.0;  // ACC of Eq. 5
  double mean_face_accuracy = 0.0;
  std::optional<double> mean_vertex_accuracy;  // over the meshes with a vertex accuracy
  double mean_impossible_island_share = 0.0;
  ConfusionMatrix confusion;  // sums over meshes (area: of area fractions)
  ClassVector iou{};          // from the summed area fractions; NaN if absent
  double mean_iou = 0.0;      // over the classes whose IoU is defined
};

// mesh         the mesh scored (#V vertices, #F triangles)
// truth        #F true labels 1..8, or kUnlabelled (0) for a face scored nowhere
//              (debris: out of the area, the face count and the confusion)
// predicted    #F predicted labels 1..8
// Throws patchseg::Error on a size mismatch, a label out of range, or a mesh of
// zero labelled area.
MeshScore score_face_labels(const TriangleMesh& mesh, const FaceData<int>& truth, const FaceData<int>& predicted);

// Scores `prediction` against the ground truth of `truth` on its input
// triangles. Face labels are scored as they are; a prediction with vertex
// labels alone is turned into face labels by vote_face_labels(options). Vertex
// labels, where given, also give the vertex accuracy, over the vertices the
// truth labels (kUnlabelled ones are left out). Throws
// patchseg::Error naming the mesh when the prediction has the wrong size.
MeshScore score_prediction(const LabeledMesh& truth, const MeshPrediction& prediction,
                           const FaceVoteOptions& options = {});

// Means and sums over meshes. Throws patchseg::Error when `scores` is empty.
DatasetScore summarize_scores(const std::vector<MeshScore>& scores);

}  // namespace patchseg
