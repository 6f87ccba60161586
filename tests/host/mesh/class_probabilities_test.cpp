#include "host/mesh/class_probabilities.hpp"

#include <catch2/catch.hpp>

using namespace patchseg;

TEST_CASE("class probabilities: rows of classes, typed by element", "[mesh][probabilities]") {
  VertexProbabilities p({0.1f, 0.7f, 0.2f, 0.5f, 0.5f, 0.0f}, 3);
  CHECK(p.rows() == 2);
  CHECK(p.classes() == 3);
  CHECK(p(1, 0) == 0.5f);
  CHECK(p.row(1)[1] == 0.5f);
  CHECK(p.argmax(0) == 1);
  CHECK(p.argmax(1) == 0);  // the first of equal values
  p(1, 2) = 0.9f;
  CHECK(p.argmax(1) == 2);
  CHECK(p.values()[5] == 0.9f);
  const FaceProbabilities zeros(4, 8);
  CHECK(zeros.rows() == 4);
  CHECK(zeros.values() == std::vector<float>(32, 0.0f));
  CHECK(VertexProbabilities().rows() == 0);
  CHECK(VertexProbabilities(0, 8).empty());
}

TEST_CASE("class probabilities: values that are no whole rows, or no class, are refused", "[mesh][probabilities]") {
  CHECK_THROWS_AS(VertexProbabilities({0.5f, 0.5f, 1.0f}, 2), Error);
  CHECK_THROWS_AS(FaceProbabilities(3, 0), Error);
  CHECK_THROWS_AS(FaceProbabilities(std::vector<float>{}, -1), Error);
}
