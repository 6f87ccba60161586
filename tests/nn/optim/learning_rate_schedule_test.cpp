// The learning-rate curve: known values of the exponential, linear and
// constant schedules.

#include <catch2/catch.hpp>

#include <cmath>

#include "host/core/error.hpp"
#include "nn/optim/learning_rate_schedule.hpp"

using namespace patchseg::nn;

TEST_CASE("exponential schedule decays 1e-3 to 1e-9 by equal factors", "[nn][schedule]") {
  const LearningRateSchedule s;  // the paper's endpoints, exponential
  const int epochs = 7;          // six steps of one decade each
  CHECK(s.rate(0, epochs) == 1e-3);
  CHECK(s.rate(epochs - 1, epochs) == 1e-9);
  for (int e = 0; e < epochs; ++e) {
    CHECK(s.rate(e, epochs) == Approx(std::pow(10.0, -3.0 - e)).epsilon(1e-12));
  }
  // 200 epochs: the middle of the run is at the geometric mean, 1e-6.
  CHECK(std::sqrt(s.rate(99, 200) * s.rate(100, 200)) == Approx(1e-6).epsilon(1e-12));
  CHECK(s.rate(0, 1) == 1e-3);
}

TEST_CASE("linear and constant schedules", "[nn][schedule]") {
  LearningRateSchedule s{ScheduleKind::kLinear, 1.0, 0.0};
  CHECK(s.rate(0, 5) == 1.0);
  CHECK(s.rate(2, 5) == Approx(0.5));
  CHECK(s.rate(4, 5) == 0.0);
  s.kind = ScheduleKind::kConstant;
  CHECK(s.rate(3, 5) == 1.0);
  CHECK(parse_schedule_kind(schedule_kind_name(ScheduleKind::kLinear)) == ScheduleKind::kLinear);
  CHECK_THROWS_AS(parse_schedule_kind("cosine"), patchseg::Error);
}

TEST_CASE("schedule rejects epochs outside the run and non-positive exponential rates", "[nn][schedule]") {
  const LearningRateSchedule s;
  CHECK_THROWS_AS(s.rate(5, 5), patchseg::Error);
  CHECK_THROWS_AS(s.rate(-1, 5), patchseg::Error);
  const LearningRateSchedule zero{ScheduleKind::kExponential, 1e-3, 0.0};
  CHECK_THROWS_AS(zero.rate(1, 5), patchseg::Error);
}
