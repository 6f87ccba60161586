#include "nn/optim/learning_rate_schedule.hpp"

#include <cmath>

#include "host/core/error.hpp"

namespace patchseg::nn {

std::string schedule_kind_name(ScheduleKind kind) {
  switch (kind) {
    case ScheduleKind::kExponential: return "exponential";
    case ScheduleKind::kLinear: return "linear";
    case ScheduleKind::kConstant: return "constant";
  }
  throw Error("learning rate schedule: unknown kind");
}

ScheduleKind parse_schedule_kind(const std::string& name) {
  if (name == "exponential") return ScheduleKind::kExponential;
  if (name == "linear") return ScheduleKind::kLinear;
  if (name == "constant") return ScheduleKind::kConstant;
  throw Error("learning rate schedule: unknown kind \"" + name +
              "\" (expected exponential, linear or constant)");
}

double LearningRateSchedule::rate(int epoch, int epochs) const {
  if (epochs <= 0 || epoch < 0 || epoch >= epochs) {
    throw Error("learning rate schedule: epoch " + std::to_string(epoch) + " is outside [0, " +
                std::to_string(epochs) + ")");
  }
  if (epochs == 1 || kind == ScheduleKind::kConstant) return start;
  const double t = static_cast<double>(epoch) / static_cast<double>(epochs - 1);
  if (kind == ScheduleKind::kLinear) return start + (end - start) * t;
  if (!(start > 0.0 && end > 0.0)) {
    throw Error("learning rate schedule: exponential decay needs positive rates, got " +
                std::to_string(start) + " -> " + std::to_string(end));
  }
  // The last epoch gets exactly `end`.
  if (epoch == epochs - 1) return end;
  return start * std::pow(end / start, t);
}

}  // namespace patchseg::nn
