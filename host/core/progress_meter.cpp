#include "host/core/progress_meter.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace patchseg {

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60)
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

ProgressMeter::ProgressMeter(std::string label, int total, std::ostream& out)
    : label_(std::move(label)),
      total_(total),
      out_(out),
      terminal_(&out == &std::cerr && ::isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()) {}

void ProgressMeter::step(const std::string& item, bool skipped) {
  ++done_;
  if (!skipped) ++timed_;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::ostringstream line;
  line << label_ << ' ' << done_ << '/' << total_ << " (" << (total_ ? 100 * done_ / total_ : 100) << "%) elapsed "
       << format_duration(elapsed);
  if (timed_ > 0 && done_ < total_) line << " eta " << format_duration(elapsed / timed_ * (total_ - done_));
  line << "  " << item << (skipped ? " (cached)" : "");
  if (terminal_)
    out_ << "\r\033[K" << line.str() << std::flush;
  else
    out_ << line.str() << '\n';
}

void ProgressMeter::finish() {
  if (terminal_) out_ << '\n';
  out_ << std::flush;
}

}  // namespace patchseg
