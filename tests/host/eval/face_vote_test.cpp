#include "host/eval/face_vote.hpp"

#include <omp.h>
#include <catch2/catch.hpp>

#include "host/core/error.hpp"

namespace {

// `n` copies of the triangle (0, 1, 2): every face sees the same three labels.
patchseg::Triangles repeated_triangle(int n) {
  patchseg::Triangles faces(n, 3);
  for (int f = 0; f < n; ++f) faces.row(f) << 0, 1, 2;
  return faces;
}

}  // namespace

TEST_CASE("two or three equal vertex labels win the vote", "[eval][vote]") {
  patchseg::Triangles faces(4, 3);
  faces << 0, 1, 2, 1, 2, 3, 2, 3, 0, 3, 0, 1;
  const patchseg::VertexData<int> labels(std::vector<int>{4, 4, 2, 2});
  // faces: (4 4 2) (4 2 2) (2 2 4) (2 4 4)
  CHECK(patchseg::vote_face_labels(faces, labels).values() == std::vector<int>{4, 2, 2, 4});
  const patchseg::VertexData<int> same(std::vector<int>{7, 7, 7, 7});
  CHECK(patchseg::vote_face_labels(faces, same).values() == std::vector<int>(4, 7));
  CHECK(patchseg::count_three_way_ties(faces, labels) == 0);
}

TEST_CASE("three-way ties: a seeded random corner, reproducible and thread-independent", "[eval][vote]") {
  const int n = 3000;
  const auto faces = repeated_triangle(n);
  const patchseg::VertexData<int> labels(std::vector<int>{1, 2, 3});
  CHECK(patchseg::count_three_way_ties(faces, labels) == n);
  patchseg::FaceVoteOptions options;
  options.seed = 42;
  const auto first = patchseg::vote_face_labels(faces, labels, options);
  CHECK(patchseg::vote_face_labels(faces, labels, options) == first);

  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto serial = patchseg::vote_face_labels(faces, labels, options);
  omp_set_num_threads(threads);
  CHECK(serial == first);

  int counts[4] = {0, 0, 0, 0};
  for (int label : first) {
    REQUIRE(label >= 1);
    REQUIRE(label <= 3);
    ++counts[label];
  }
  // Each corner about a third of the time (expected 1000, sd about 26).
  for (int c = 1; c <= 3; ++c) {
    CHECK(counts[c] > 850);
    CHECK(counts[c] < 1150);
  }
  options.seed = 43;
  const auto other = patchseg::vote_face_labels(faces, labels, options);
  int differing = 0;
  for (int f = 0; f < n; ++f) differing += other[static_cast<std::size_t>(f)] != first[static_cast<std::size_t>(f)];
  CHECK(differing > n / 2);  // two independent picks differ 2/3 of the time
}

TEST_CASE("three-way ties: the most confident vertex", "[eval][vote]") {
  const auto faces = repeated_triangle(1);
  const patchseg::VertexData<int> labels(std::vector<int>{1, 2, 3});
  patchseg::FaceVoteOptions options;
  options.tie_break = patchseg::VoteTieBreak::kMostConfident;
  CHECK(patchseg::vote_face_labels(faces, labels, options,
                                   patchseg::VertexData<double>(std::vector<double>{0.2, 0.9, 0.5}))[0] == 2);
  CHECK(patchseg::vote_face_labels(faces, labels, options,
                                   patchseg::VertexData<double>(std::vector<double>{0.4, 0.4, 0.4}))[0] == 1);
  CHECK_THROWS_AS(patchseg::vote_face_labels(faces, labels, options), patchseg::Error);
}

TEST_CASE("the vote rejects a face naming a vertex without a label", "[eval][vote]") {
  const auto faces = repeated_triangle(2);
  CHECK_THROWS_AS(patchseg::vote_face_labels(faces, patchseg::VertexData<int>(std::vector<int>{1, 2})),
                  patchseg::Error);
  CHECK(patchseg::parse_vote_tie_break("confident") == patchseg::VoteTieBreak::kMostConfident);
  CHECK_THROWS_AS(patchseg::parse_vote_tie_break("coin"), patchseg::Error);
}

TEST_CASE("the probability vote: a face's row is the mean of its corners' rows", "[eval][vote]") {
  patchseg::Triangles faces(2, 3);
  faces << 0, 1, 2, 1, 3, 2;
  // Two classes; vertex 1 is sure of class 1, vertices 0 and 2 lean to class 0.
  const patchseg::VertexProbabilities vertices({0.6f, 0.4f, 0.0f, 1.0f, 0.6f, 0.4f, 0.2f, 0.8f}, 2);
  const patchseg::FaceProbabilities rows = patchseg::mean_corner_probabilities(faces, vertices);
  REQUIRE(rows.rows() == 2);
  REQUIRE(rows.classes() == 2);
  // Face 0: two of its three corners lean to class 0, yet the mean is class 1's.
  CHECK(rows(0, 0) == Approx(1.2 / 3.0));
  CHECK(rows(0, 1) == Approx(1.8 / 3.0));
  CHECK(rows(1, 0) == Approx(0.8 / 3.0));
  CHECK(rows(1, 1) == Approx(2.2 / 3.0));
  // Face 1 names vertex 3; three rows do not cover it.
  CHECK_THROWS_AS(patchseg::mean_corner_probabilities(faces, patchseg::VertexProbabilities(3, 2)), patchseg::Error);
}

TEST_CASE("face vote rules have names", "[eval][vote]") {
  for (const auto vote : {patchseg::FaceVote::kProbability, patchseg::FaceVote::kMajority})
    CHECK(patchseg::parse_face_vote(patchseg::to_string(vote)) == vote);
  CHECK_THROWS_AS(patchseg::parse_face_vote("soft"), patchseg::Error);
}
