#include "host/dataset/label_transfer.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"
#include "host/mesh/mesh_geometry.hpp"

namespace patchseg {
namespace {

using ClassWeights = std::array<double, kNumBodyParts>;

// The labels with the largest weight, as a bit mask over slots; weights equal
// to the maximum exactly count as tied (inputs are sums of the same kind of
// terms, and a rule for near ties would itself be arbitrary).
unsigned best_mask(const ClassWeights& weights, unsigned among) {
  double best = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < kNumBodyParts; ++c)
    if ((among >> c) & 1u) best = std::max(best, weights[static_cast<std::size_t>(c)]);
  unsigned mask = 0;
  for (int c = 0; c < kNumBodyParts; ++c)
    if (((among >> c) & 1u) && weights[static_cast<std::size_t>(c)] == best) mask |= 1u << c;
  return mask;
}

int smallest_label(unsigned mask) {
  for (int c = 0; c < kNumBodyParts; ++c)
    if ((mask >> c) & 1u) return c + kFirstBodyPart;
  return kUnlabelled;
}

void check_label(int label, const char* what, int index) {
  if (!is_body_part_label(label))
    throw Error(std::string(what) + " " + std::to_string(index) + " has label " + std::to_string(label) +
                " outside 1..8");
}

double edge_length(const TriangleMesh& mesh, const MeshTopology& topology, int e) {
  return (mesh.vertex(topology.edges(e, 0)) - mesh.vertex(topology.edges(e, 1))).norm();
}

// Vertices still kUnlabelled take the label of the nearest labelled vertex
// (smallest index on equal distance), except those marked in `keep`. Brute
// force: such vertices are isolated ones, a handful per mesh at most.
void fill_from_nearest(const TriangleMesh& mesh, VertexData<int>& labels, const std::vector<bool>& keep = {}) {
  std::vector<int> labelled;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (labels[static_cast<std::size_t>(v)] != kUnlabelled) labelled.push_back(v);
  if (labelled.empty()) throw Error("cannot label vertices: the mesh has no labelled element");
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (labels[static_cast<std::size_t>(v)] != kUnlabelled) continue;
    if (!keep.empty() && keep[static_cast<std::size_t>(v)]) continue;
    double best = std::numeric_limits<double>::infinity();
    int nearest = labelled.front();
    for (int u : labelled) {
      const double d = (mesh.vertex(u) - mesh.vertex(v)).squaredNorm();
      if (d < best) {
        best = d;
        nearest = u;
      }
    }
    labels[static_cast<std::size_t>(v)] = labels[static_cast<std::size_t>(nearest)];
  }
}

void check_edge_inputs(const MeshTopology& topology, const EdgeData<int>& edge_labels,
                       const EdgeData<SoftLabel>& edge_scores) {
  const auto ne = static_cast<std::size_t>(topology.num_edges());
  if (edge_labels.size() != ne)
    throw Error(std::to_string(edge_labels.size()) + " edge labels for " + std::to_string(ne) + " edges");
  if (!edge_scores.empty() && edge_scores.size() != ne)
    throw Error(std::to_string(edge_scores.size()) + " soft edge labels for " + std::to_string(ne) + " edges");
  for (std::size_t e = 0; e < ne; ++e) check_label(edge_labels[e], "edge", static_cast<int>(e));
}

// Two or three equal labels among a, b, c: that label; otherwise kUnlabelled.
int majority_of_three(int a, int b, int c) {
  if (a == b || a == c) return a;
  if (b == c) return b;
  return kUnlabelled;
}

}  // namespace

FaceData<int> face_labels_from_edge_labels(const TriangleMesh& mesh, const MeshTopology& topology,
                                           const EdgeData<int>& edge_labels, const EdgeData<SoftLabel>& edge_scores) {
  check_edge_inputs(topology, edge_labels, edge_scores);
  const int nf = mesh.num_faces();
  FaceData<int> labels(static_cast<std::size_t>(nf), kUnlabelled);
  for (int f = 0; f < nf; ++f) {
    std::array<int, 3> e{};
    std::array<int, 3> l{};
    for (int k = 0; k < 3; ++k) {
      e[k] = topology.face_edges(f, k);
      l[k] = edge_labels[static_cast<std::size_t>(e[k])];
    }
    int label = majority_of_three(l[0], l[1], l[2]);
    if (label == kUnlabelled) {
      const unsigned candidates =
          (1u << body_part_slot(l[0])) | (1u << body_part_slot(l[1])) | (1u << body_part_slot(l[2]));
      unsigned mask = candidates;
      if (!edge_scores.empty()) {
        ClassWeights sum{};
        for (int k = 0; k < 3; ++k)
          for (int c = 0; c < kNumBodyParts; ++c)
            sum[static_cast<std::size_t>(c)] +=
                edge_scores[static_cast<std::size_t>(e[k])][static_cast<std::size_t>(c)];
        mask = best_mask(sum, candidates);
      }
      if (__builtin_popcount(mask) > 1) {
        ClassWeights length{};
        for (int k = 0; k < 3; ++k) length[body_part_slot(l[k])] = edge_length(mesh, topology, e[k]);
        mask = best_mask(length, mask);
      }
      label = smallest_label(mask);
    }
    labels[static_cast<std::size_t>(f)] = label;
  }
  return labels;
}

constexpr NamedValue<VertexLabelRule> kVertexLabelRuleNames[] = {{VertexLabelRule::kEdgeLengthMajority, "edge-length"},
                                                                 {VertexLabelRule::kFaceAreaMajority, "face-area"}};

std::string to_string(VertexLabelRule rule) { return name_of(kVertexLabelRuleNames, rule); }

VertexLabelRule parse_vertex_label_rule(const std::string& name) {
  return value_named(kVertexLabelRuleNames, name, "vertex label rule");
}

VertexData<int> vertex_labels_from_edge_labels(const TriangleMesh& mesh, const MeshTopology& topology,
                                               const EdgeData<int>& edge_labels, const EdgeData<SoftLabel>& edge_scores,
                                               VertexLabelRule rule) {
  if (rule == VertexLabelRule::kFaceAreaMajority)
    return vertex_labels_from_face_labels(mesh, face_labels_from_edge_labels(mesh, topology, edge_labels, edge_scores));

  check_edge_inputs(topology, edge_labels, edge_scores);
  const int nv = mesh.num_vertices();
  std::vector<ClassWeights> length(static_cast<std::size_t>(nv), ClassWeights{});
  std::vector<ClassWeights> score(static_cast<std::size_t>(nv), ClassWeights{});
  std::vector<unsigned> present(static_cast<std::size_t>(nv), 0u);
  for (int e = 0; e < topology.num_edges(); ++e) {
    const int label = edge_labels[static_cast<std::size_t>(e)];
    const double len = edge_length(mesh, topology, e);
    for (int end = 0; end < 2; ++end) {
      const auto v = static_cast<std::size_t>(topology.edges(e, end));
      length[v][body_part_slot(label)] += len;
      present[v] |= 1u << body_part_slot(label);
      if (!edge_scores.empty())
        for (int c = 0; c < kNumBodyParts; ++c)
          score[v][static_cast<std::size_t>(c)] +=
              edge_scores[static_cast<std::size_t>(e)][static_cast<std::size_t>(c)];
    }
  }
  VertexData<int> labels(static_cast<std::size_t>(nv), kUnlabelled);
  for (std::size_t v = 0; v < static_cast<std::size_t>(nv); ++v) {
    if (present[v] == 0u) continue;
    unsigned mask = best_mask(length[v], present[v]);
    if (__builtin_popcount(mask) > 1) mask = best_mask(score[v], mask);
    labels[v] = smallest_label(mask);
  }
  fill_from_nearest(mesh, labels);
  return labels;
}

VertexData<int> vertex_labels_from_face_labels(const TriangleMesh& mesh, const FaceData<int>& face_labels) {
  const int nf = mesh.num_faces();
  const int nv = mesh.num_vertices();
  if (face_labels.size() != static_cast<std::size_t>(nf))
    throw Error(std::to_string(face_labels.size()) + " face labels for " + std::to_string(nf) + " faces");
  const FaceData<double> area = face_areas(mesh);
  std::vector<ClassWeights> area_sum(static_cast<std::size_t>(nv), ClassWeights{});
  std::vector<ClassWeights> count(static_cast<std::size_t>(nv), ClassWeights{});
  std::vector<unsigned> present(static_cast<std::size_t>(nv), 0u);
  std::vector<bool> in_unlabelled_face(static_cast<std::size_t>(nv), false);
  for (int f = 0; f < nf; ++f) {
    const int label = face_labels[static_cast<std::size_t>(f)];
    if (label == kUnlabelled) {
      for (int k = 0; k < 3; ++k) in_unlabelled_face[static_cast<std::size_t>(mesh.faces(f, k))] = true;
      continue;
    }
    check_label(label, "face", f);
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(mesh.faces(f, k));
      if (k > 0 && mesh.faces(f, k) == mesh.faces(f, 0)) continue;
      if (k > 1 && mesh.faces(f, k) == mesh.faces(f, 1)) continue;
      area_sum[v][body_part_slot(label)] += area[static_cast<std::size_t>(f)];
      count[v][body_part_slot(label)] += 1.0;
      present[v] |= 1u << body_part_slot(label);
    }
  }
  VertexData<int> labels(static_cast<std::size_t>(nv), kUnlabelled);
  for (std::size_t v = 0; v < static_cast<std::size_t>(nv); ++v) {
    if (present[v] == 0u) continue;
    unsigned mask = best_mask(area_sum[v], present[v]);
    if (__builtin_popcount(mask) > 1) mask = best_mask(count[v], mask);
    labels[v] = smallest_label(mask);
  }
  // A vertex of unlabelled faces alone (debris) stays unlabelled; one in no face takes its nearest neighbour's.
  fill_from_nearest(mesh, labels, in_unlabelled_face);
  return labels;
}

FaceData<int> face_labels_from_vertex_labels(const TriangleMesh& mesh, const VertexData<int>& vertex_labels) {
  const int nf = mesh.num_faces();
  if (vertex_labels.size() != static_cast<std::size_t>(mesh.num_vertices()))
    throw Error(std::to_string(vertex_labels.size()) + " vertex labels for " + std::to_string(mesh.num_vertices()) +
                " vertices");
  for (std::size_t v = 0; v < vertex_labels.size(); ++v) check_label(vertex_labels[v], "vertex", static_cast<int>(v));
  FaceData<int> labels(static_cast<std::size_t>(nf), kUnlabelled);
  for (int f = 0; f < nf; ++f) {
    std::array<int, 3> l{};
    for (int k = 0; k < 3; ++k) l[k] = vertex_labels[static_cast<std::size_t>(mesh.faces(f, k))];
    int label = majority_of_three(l[0], l[1], l[2]);
    if (label == kUnlabelled) {
      int best_corner = 0;
      double best_angle = -1.0;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d p = mesh.vertex(mesh.faces(f, k));
        const Eigen::Vector3d a = mesh.vertex(mesh.faces(f, (k + 1) % 3)) - p;
        const Eigen::Vector3d b = mesh.vertex(mesh.faces(f, (k + 2) % 3)) - p;
        const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
        if (angle > best_angle) {
          best_angle = angle;
          best_corner = k;
        }
      }
      label = l[static_cast<std::size_t>(best_corner)];
    }
    labels[static_cast<std::size_t>(f)] = label;
  }
  return labels;
}

namespace {

Eigen::Vector3d face_centroid(const TriangleMesh& mesh, int f) {
  return (mesh.vertex(mesh.faces(f, 0)) + mesh.vertex(mesh.faces(f, 1)) + mesh.vertex(mesh.faces(f, 2))) / 3.0;
}

}  // namespace

FaceData<int> face_labels_by_nearest_face(const TriangleMesh& source, const FaceData<int>& source_labels,
                                          const TriangleMesh& target) {
  const int ns = source.num_faces(), nt = target.num_faces();
  if (source_labels.size() != static_cast<std::size_t>(ns))
    throw Error(std::to_string(source_labels.size()) + " face labels for " + std::to_string(ns) + " faces");
  if (ns == 0) throw Error("no source faces to take labels from");
  std::vector<Eigen::Vector3d> centroids(static_cast<std::size_t>(ns));
  for (int f = 0; f < ns; ++f) centroids[static_cast<std::size_t>(f)] = face_centroid(source, f);
  FaceData<int> labels(static_cast<std::size_t>(nt), kUnlabelled);
#pragma omp parallel for schedule(static)
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector3d c = face_centroid(target, t);
    int best = 0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int f = 0; f < ns; ++f) {
      const double d = (centroids[static_cast<std::size_t>(f)] - c).squaredNorm();
      if (d < best_distance) best_distance = d, best = f;
    }
    labels[static_cast<std::size_t>(t)] = source_labels[static_cast<std::size_t>(best)];
  }
  return labels;
}

}  // namespace patchseg
