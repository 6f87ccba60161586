#include "nn/optim/learning_rate_schedule.hpp"

#include <cmath>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"

namespace patchseg::nn {

constexpr NamedValue<ScheduleKind> kScheduleNames[] = {{ScheduleKind::kExponential, "exponential"},
                                                       {ScheduleKind::kLinear, "linear"},
                                                       {ScheduleKind::kConstant, "constant"}};

std::string schedule_kind_name(ScheduleKind kind) { return name_of(kScheduleNames, kind); }

ScheduleKind parse_schedule_kind(const std::string& name) {
  return value_named(kScheduleNames, name, "learning rate schedule");
}

double LearningRateSchedule::rate(int epoch, int epochs) const {
  if (epochs <= 0 || epoch < 0 || epoch >= epochs) {
    throw Error("learning rate schedule: epoch " + std::to_string(epoch) + " is outside [0, " + std::to_string(epochs) +
                ")");
  }
  if (epochs == 1 || kind == ScheduleKind::kConstant) return start;
  const double t = static_cast<double>(epoch) / static_cast<double>(epochs - 1);
  if (kind == ScheduleKind::kLinear) return start + (end - start) * t;
  if (!(start > 0.0 && end > 0.0)) {
    throw Error("learning rate schedule: exponential decay needs positive rates, got " + std::to_string(start) +
                " -> " + std::to_string(end));
  }
  // The last epoch gets exactly `end`.
  if (epoch == epochs - 1) return end;
  return start * std::pow(end / start, t);
}

}  // namespace patchseg::nn
