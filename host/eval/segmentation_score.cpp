#include "host/eval/segmentation_score.hpp"

#include <cmath>
#include <limits>

#include "host/core/error.hpp"
#include "host/eval/part_graph.hpp"
#include "host/mesh/mesh_geometry.hpp"

namespace patchseg {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Ground truth may hold kUnlabelled (debris, scored nowhere); predictions may not.
void check_labels(const std::vector<int>& labels, const std::string& what, bool allow_unlabelled = false) {
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (!is_body_part_label(labels[i]) && !(allow_unlabelled && labels[i] == kUnlabelled))
      throw Error(what + " " + std::to_string(i) + " has label " + std::to_string(labels[i]) + " outside 1..8");
}

// IoU per class from an area confusion matrix (any common scale).
ClassVector iou_from_confusion(const ClassMatrix<double>& area) {
  ClassVector iou{};
  for (std::size_t c = 0; c < static_cast<std::size_t>(kNumBodyParts); ++c) {
    double row = 0.0, column = 0.0;
    for (std::size_t k = 0; k < static_cast<std::size_t>(kNumBodyParts); ++k) {
      row += area[c][k];
      column += area[k][c];
    }
    const double intersection = area[c][c];
    const double union_area = row + column - intersection;
    iou[c] = union_area > 0.0 ? intersection / union_area : kNaN;
  }
  return iou;
}

}  // namespace

MeshScore score_face_labels(const TriangleMesh& mesh, const FaceData<int>& truth, const FaceData<int>& predicted) {
  const auto nf = static_cast<std::size_t>(mesh.num_faces());
  if (truth.size() != nf || predicted.size() != nf)
    throw Error("face labels: " + std::to_string(truth.size()) + " true and " + std::to_string(predicted.size()) +
                " predicted for " + std::to_string(nf) + " faces");
  check_labels(truth.values(), "true face", true);
  check_labels(predicted.values(), "predicted face");
  const FaceData<double> area = face_areas(mesh);
  double total = 0.0;
  long long labelled_faces = 0;
  for (std::size_t f = 0; f < nf; ++f)
    if (truth[f] != kUnlabelled) {
      total += area[f];
      ++labelled_faces;
    }
  if (!(total > 0.0)) throw Error("cannot score a mesh of zero labelled area");

  MeshScore score;
  score.num_faces = mesh.num_faces();
  score.num_vertices = mesh.num_vertices();
  double correct_area = 0.0;
  long long correct_faces = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    if (truth[f] == kUnlabelled) continue;
    const std::size_t t = body_part_slot(truth[f]);
    const std::size_t p = body_part_slot(predicted[f]);
    score.confusion.area[t][p] += area[f] / total;
    ++score.confusion.faces[t][p];
    if (t == p) {
      correct_area += area[f];
      ++correct_faces;
    }
  }
  score.area_accuracy = correct_area / total;
  score.face_accuracy = static_cast<double>(correct_faces) / static_cast<double>(labelled_faces);
  score.iou = iou_from_confusion(score.confusion.area);
  score.impossible_island_share = impossible_island_share(mesh, predicted, PartGraph::body());
  return score;
}

MeshScore score_prediction(const LabeledMesh& truth, const MeshPrediction& prediction, const FaceVoteOptions& options) {
  const TriangleMesh& mesh = truth.mesh.input;
  const std::string& name = truth.entry.name;
  const bool per_vertex = !prediction.vertex_labels.empty();
  const bool per_face = !prediction.face_labels.empty();
  if (!per_vertex && !per_face) throw Error(name + ": a prediction needs vertex labels, face labels or both");
  if (per_vertex) {
    const VertexData<int>& labels = prediction.vertex_labels;
    if (labels.size() != static_cast<std::size_t>(mesh.num_vertices()))
      throw Error(name + ": " + std::to_string(labels.size()) + " predicted vertex labels for " +
                  std::to_string(mesh.num_vertices()) + " vertices");
    check_labels(labels.values(), name + ": predicted vertex");
  }
  if (per_face && prediction.face_labels.size() != static_cast<std::size_t>(mesh.num_faces()))
    throw Error(name + ": " + std::to_string(prediction.face_labels.size()) + " predicted face labels for " +
                std::to_string(mesh.num_faces()) + " triangles");
  MeshScore score = score_face_labels(
      mesh, truth.face_labels,
      per_face ? prediction.face_labels
               : vote_face_labels(mesh.faces, prediction.vertex_labels, options, prediction.vertex_confidence));
  if (per_vertex) {
    const VertexData<int>& labels = prediction.vertex_labels;
    long long correct = 0, labelled = 0;
    for (std::size_t v = 0; v < labels.size(); ++v) {
      if (truth.vertex_labels[v] == kUnlabelled) continue;
      ++labelled;
      if (labels[v] == truth.vertex_labels[v]) ++correct;
    }
    if (labelled > 0) score.vertex_accuracy = static_cast<double>(correct) / static_cast<double>(labelled);
    score.vote_ties = count_three_way_ties(mesh.faces, labels);
  }
  score.name = name;
  return score;
}

DatasetScore summarize_scores(const std::vector<MeshScore>& scores) {
  if (scores.empty()) throw Error("no mesh scores to summarize");
  DatasetScore summary;
  summary.num_meshes = static_cast<int>(scores.size());
  double vertex_sum = 0.0;
  int vertex_meshes = 0;
  for (const MeshScore& s : scores) {
    summary.mean_area_accuracy += s.area_accuracy;
    summary.mean_face_accuracy += s.face_accuracy;
    summary.mean_impossible_island_share += s.impossible_island_share;
    if (s.vertex_accuracy) {
      vertex_sum += *s.vertex_accuracy;
      ++vertex_meshes;
    }
    for (std::size_t t = 0; t < static_cast<std::size_t>(kNumBodyParts); ++t)
      for (std::size_t p = 0; p < static_cast<std::size_t>(kNumBodyParts); ++p) {
        summary.confusion.area[t][p] += s.confusion.area[t][p];
        summary.confusion.faces[t][p] += s.confusion.faces[t][p];
      }
  }
  const double n = static_cast<double>(scores.size());
  summary.mean_area_accuracy /= n;
  summary.mean_face_accuracy /= n;
  summary.mean_impossible_island_share /= n;
  if (vertex_meshes > 0) summary.mean_vertex_accuracy = vertex_sum / vertex_meshes;
  summary.iou = iou_from_confusion(summary.confusion.area);
  double iou_sum = 0.0;
  int defined = 0;
  for (double v : summary.iou)
    if (!std::isnan(v)) {
      iou_sum += v;
      ++defined;
    }
  summary.mean_iou = defined > 0 ? iou_sum / defined : kNaN;
  return summary;
}

}  // namespace patchseg
