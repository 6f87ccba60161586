#pragma once
// Per-vertex predictions become per-face labels. The paper's evaluation
// (Sec. 4.2) votes by majority: the label held by two or three of a face's
// vertices wins; where all three differ, one vertex's label is picked at
// random. With the vertices' probabilities at hand a face can instead take
// the part of the largest mean probability over its corners, so that one
// sure corner outweighs two that hesitate (docs/METHOD.md, "Face labels").

#include <cstdint>
#include <string>
#include <vector>

#include "host/mesh/class_probabilities.hpp"

namespace patchseg {

enum class FaceVote {
  // The part of the largest mean probability over the face's corners
  // (mean_corner_probabilities), smoothed over the faces around it first.
  kProbability,
  // The paper's majority of the corners' labels (vote_face_labels).
  kMajority,
};

std::string to_string(FaceVote vote);               // "probability", "majority"
FaceVote parse_face_vote(const std::string& name);  // throws patchseg::Error

// faces                 #F by 3 vertex indices
// vertex_probabilities  one row per vertex
// Returns per face the mean of its three corners' rows. Throws
// patchseg::Error when a face names a vertex without a row.
FaceProbabilities mean_corner_probabilities(const Triangles& faces, const VertexProbabilities& vertex_probabilities);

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
