#pragma once
// The learning rate of each epoch. The paper decreases the rate "from 1e-3 to
// 1e-9 with increasing epochs" without giving the curve; the default is
// log-linear (exponential) decay, which spends equal numbers of epochs on
// every decade of the rate:
//   kExponential  rate(e) = start * (end / start)^(e / (E - 1))
//   kLinear       rate(e) = start + (end - start) * e / (E - 1)
//   kConstant     rate(e) = start
// for epochs e = 0 .. E - 1 (E = 1 gives `start`). The rate is a pure
// function of (e, E), so a resumed run uses the same rates.

#include <string>

namespace patchseg::nn {

enum class ScheduleKind { kExponential, kLinear, kConstant };

// "exponential", "linear", "constant"; parse throws patchseg::Error on others.
std::string schedule_kind_name(ScheduleKind kind);
ScheduleKind parse_schedule_kind(const std::string& name);

struct LearningRateSchedule {
  ScheduleKind kind = ScheduleKind::kExponential;
  double start = 1e-3;  // the paper's first rate
  double end = 1e-9;    // the paper's last rate
  // The rate of epoch `epoch` (0-based) of `epochs`. Throws patchseg::Error
  // unless 0 <= epoch < epochs, and for exponential decay unless start, end > 0.
  double rate(int epoch, int epochs) const;
  friend bool operator==(const LearningRateSchedule&, const LearningRateSchedule&) = default;
};

}  // namespace patchseg::nn
