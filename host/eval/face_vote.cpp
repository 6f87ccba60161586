#include "host/eval/face_vote.hpp"

#include <string>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"

namespace patchseg {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// `what` says what there is one of per vertex, e.g. "vertex labels".
void check_face_indices(const Triangles& faces, std::size_t num_vertices, const std::string& what) {
  for (int f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (faces(f, k) < 0 || static_cast<std::size_t>(faces(f, k)) >= num_vertices)
        throw Error("face " + std::to_string(f) + " names vertex " + std::to_string(faces(f, k)) + " but there are " +
                    std::to_string(num_vertices) + " " + what);
}

}  // namespace

constexpr NamedValue<FaceVote> kFaceVoteNames[] = {{FaceVote::kProbability, "probability"},
                                                   {FaceVote::kMajority, "majority"}};

std::string to_string(FaceVote vote) { return name_of(kFaceVoteNames, vote); }

FaceVote parse_face_vote(const std::string& name) { return value_named(kFaceVoteNames, name, "face vote"); }

FaceProbabilities mean_corner_probabilities(const Triangles& faces, const VertexProbabilities& vertex_probabilities) {
  check_face_indices(faces, vertex_probabilities.rows(), "rows of vertex probabilities");
  const int classes = vertex_probabilities.classes();
  const int nf = static_cast<int>(faces.rows());
  FaceProbabilities out(static_cast<std::size_t>(nf), classes);
#pragma omp parallel for schedule(static)
  for (int f = 0; f < nf; ++f) {
    float* row = out.row(static_cast<std::size_t>(f));
    for (int k = 0; k < 3; ++k) {
      const float* corner = vertex_probabilities.row(static_cast<std::size_t>(faces(f, k)));
      for (int c = 0; c < classes; ++c) row[c] += corner[c] / 3.0f;
    }
  }
  return out;
}

constexpr NamedValue<VoteTieBreak> kTieBreakNames[] = {{VoteTieBreak::kRandom, "random"},
                                                       {VoteTieBreak::kMostConfident, "confident"}};

std::string to_string(VoteTieBreak tie_break) { return name_of(kTieBreakNames, tie_break); }

VoteTieBreak parse_vote_tie_break(const std::string& name) { return value_named(kTieBreakNames, name, "tie-break"); }

FaceData<int> vote_face_labels(const Triangles& faces, const VertexData<int>& vertex_labels,
                               const FaceVoteOptions& options, const VertexData<double>& confidence) {
  check_face_indices(faces, vertex_labels.size(), "vertex labels");
  if (options.tie_break == VoteTieBreak::kMostConfident && confidence.size() != vertex_labels.size())
    throw Error("the most-confident tie-break needs one confidence per vertex: " + std::to_string(confidence.size()) +
                " for " + std::to_string(vertex_labels.size()) + " vertices");
  const int nf = static_cast<int>(faces.rows());
  FaceData<int> labels(static_cast<std::size_t>(nf));
#pragma omp parallel for schedule(static)
  for (int f = 0; f < nf; ++f) {
    const int v0 = faces(f, 0), v1 = faces(f, 1), v2 = faces(f, 2);
    const int a = vertex_labels[static_cast<std::size_t>(v0)];
    const int b = vertex_labels[static_cast<std::size_t>(v1)];
    const int c = vertex_labels[static_cast<std::size_t>(v2)];
    int label;
    if (a == b || a == c) {
      label = a;
    } else if (b == c) {
      label = b;
    } else if (options.tie_break == VoteTieBreak::kRandom) {
      const std::uint64_t draw = splitmix64(options.seed ^ splitmix64(static_cast<std::uint64_t>(f)));
      const int corner = static_cast<int>(draw % 3);
      label = corner == 0 ? a : (corner == 1 ? b : c);
    } else {
      const double ca = confidence[static_cast<std::size_t>(v0)];
      const double cb = confidence[static_cast<std::size_t>(v1)];
      const double cc = confidence[static_cast<std::size_t>(v2)];
      label = a;
      double best = ca;
      if (cb > best) {
        label = b;
        best = cb;
      }
      if (cc > best) label = c;
    }
    labels[static_cast<std::size_t>(f)] = label;
  }
  return labels;
}

int count_three_way_ties(const Triangles& faces, const VertexData<int>& vertex_labels) {
  check_face_indices(faces, vertex_labels.size(), "vertex labels");
  int ties = 0;
  for (int f = 0; f < faces.rows(); ++f) {
    const int a = vertex_labels[static_cast<std::size_t>(faces(f, 0))];
    const int b = vertex_labels[static_cast<std::size_t>(faces(f, 1))];
    const int c = vertex_labels[static_cast<std::size_t>(faces(f, 2))];
    if (a != b && a != c && b != c) ++ties;
  }
  return ties;
}

}  // namespace patchseg
