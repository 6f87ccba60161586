#pragma once
// Per-vertex predictions become per-face labels by the vote of the paper's
// evaluation (Sec. 4.2): the label held by two or three of a face's vertices
// wins; where all three differ, one vertex's label is picked at random.

#include <cstdint>
#include <string>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

enum class VoteTieBreak {
  // The paper's rule: a random corner. The pick of face f depends only on
  // (seed, f), so it is reproducible and independent of thread count.
  kRandom,
  // The corner whose vertex has the largest confidence (first corner on a tie).
  kMostConfident,
};

struct FaceVoteOptions {
  VoteTieBreak tie_break = VoteTieBreak::kRandom;
  std::uint64_t seed = 0;  // kRandom only
};

std::string to_string(VoteTieBreak tie_break);               // "random", "confident"
VoteTieBreak parse_vote_tie_break(const std::string& name);  // throws patchseg::Error

// faces          #F by 3 vertex indices
// vertex_labels  #V labels (any integers; compared for equality only)
// confidence     #V confidences of the predicted labels (e.g. softmax
//                probability); required for kMostConfident, ignored otherwise
// Returns #F labels. Throws patchseg::Error on mismatched sizes.
FaceData<int> vote_face_labels(const Triangles& faces, const VertexData<int>& vertex_labels,
                               const FaceVoteOptions& options = {},
                               const VertexData<double>& confidence = VertexData<double>());

// Number of faces whose three vertex labels all differ (where the tie-break decides).
int count_three_way_ties(const Triangles& faces, const VertexData<int>& vertex_labels);

}  // namespace patchseg
