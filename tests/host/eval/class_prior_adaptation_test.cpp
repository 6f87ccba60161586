#include "host/eval/class_prior_adaptation.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "host/core/error.hpp"

using namespace patchseg;

namespace {

float row_sum(const VertexProbabilities& p, int v) {
  float s = 0.0f;
  for (int c = 0; c < p.classes(); ++c) s += p(v, c);
  return s;
}

}  // namespace

TEST_CASE("class prior: exponent 0 and uniform means change nothing", "[eval][prior]") {
  VertexProbabilities p({0.6f, 0.4f, 0.2f, 0.8f}, 2);
  const VertexProbabilities original = p;
  adapt_class_prior(p, 0.0);
  CHECK(p == original);
  // Rows whose mean is uniform: the prior is flat, so no row moves.
  VertexProbabilities balanced({0.7f, 0.3f, 0.3f, 0.7f}, 2);
  adapt_class_prior(balanced, 1.0);
  CHECK(balanced(0, 0) == Approx(0.7f));
  CHECK(balanced(0, 1) == Approx(0.3f));
  CHECK(balanced(1, 0) == Approx(0.3f));
  CHECK(balanced(1, 1) == Approx(0.7f));
}

TEST_CASE("class prior: Bayes' rule with the mean probabilities as prior", "[eval][prior]") {
  // Three vertices sure of class 0, one undecided leaning to class 1; the
  // prior is their mean, 0.7875 for class 0.
  VertexProbabilities p({0.9f, 0.1f, 0.9f, 0.1f, 0.9f, 0.1f, 0.45f, 0.55f}, 2);
  const double prior0 = (0.9 * 3 + 0.45) / 4, prior1 = 1.0 - prior0;
  SECTION("full correction: p(c | x) pi_c, renormalized; the undecided vertex joins the majority") {
    adapt_class_prior(p, 1.0);
    const double a = 0.45 * prior0, b = 0.55 * prior1;
    CHECK(p(3, 0) == Approx(a / (a + b)));
    CHECK(p(3, 1) == Approx(b / (a + b)));
    CHECK(p(3, 0) > p(3, 1));
    const double c = 0.9 * prior0, d = 0.1 * prior1;
    CHECK(p(0, 0) == Approx(c / (c + d)));
  }
  SECTION("half correction: pi_c^0.5") {
    adapt_class_prior(p, 0.5);
    const double a = 0.45 * std::sqrt(prior0), b = 0.55 * std::sqrt(prior1);
    CHECK(p(3, 0) == Approx(a / (a + b)));
  }
  for (int v = 0; v < 4; ++v) CHECK(row_sum(p, v) == Approx(1.0f));
}

TEST_CASE("class prior: a class no vertex holds stays at zero; a negative exponent is refused", "[eval][prior]") {
  VertexProbabilities p({0.5f, 0.5f, 0.0f, 0.2f, 0.8f, 0.0f}, 3);
  adapt_class_prior(p, 1.0);
  CHECK(p(0, 2) == 0.0f);
  CHECK(p(1, 2) == 0.0f);
  CHECK(row_sum(p, 0) == Approx(1.0f));
  VertexProbabilities empty(0, 8);
  adapt_class_prior(empty, 1.0);
  CHECK(empty.empty());
  CHECK_THROWS_AS(adapt_class_prior(p, -1.0), Error);
}
