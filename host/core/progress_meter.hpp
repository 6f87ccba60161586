#pragma once
// A progress line for long jobs: done/total, percentage, elapsed time and the
// estimated time left, on stderr (one line per step when it is not a terminal).

#include <chrono>
#include <ostream>
#include <string>

namespace patchseg {

class ProgressMeter {
 public:
  ProgressMeter(std::string label, int total, std::ostream& out);

  // Records that one more item is done (skipped items count as done but do
  // not enter the time estimate) and redraws the line.
  void step(const std::string& item, bool skipped = false);
  // Ends the line.
  void finish();

 private:
  std::string label_;
  int total_;
  int done_ = 0;
  int timed_ = 0;
  std::ostream& out_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
};

// "1h02m", "3m05s", "12s".
std::string format_duration(double seconds);

}  // namespace patchseg
