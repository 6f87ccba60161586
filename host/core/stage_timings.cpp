#include "host/core/stage_timings.hpp"

#include <cstdio>
#include <numeric>

#include "host/core/named_values.hpp"

namespace patchseg {

namespace {

constexpr NamedValue<Stage> kStageNames[] = {
    {Stage::kRead, "reading and validation"},
    {Stage::kSetup, "model and device"},
    {Stage::kSimplify, "simplification"},
    {Stage::kSpectrum, "spectrum"},
    {Stage::kDescriptors, "descriptors"},
    {Stage::kAgd, "AGD geodesics"},
    {Stage::kPatches, "geodesics and patches"},
    {Stage::kMaps, "maps"},
    {Stage::kGridMaps, "grid maps"},
    {Stage::kRaster, "raster"},
    {Stage::kNetwork, "network"},
    {Stage::kSmoothingAndVote, "smoothing and vote"},
    {Stage::kWrite, "writing"},
};

}  // namespace

std::string stage_name(Stage stage) { return name_of(kStageNames, stage); }

void StageTimings::add(Stage stage, double seconds) {
  const std::lock_guard lock(mutex_);
  seconds_[static_cast<std::size_t>(stage)] += seconds;
  ran_[static_cast<std::size_t>(stage)] = true;
}

double StageTimings::seconds(Stage stage) const {
  const std::lock_guard lock(mutex_);
  return seconds_[static_cast<std::size_t>(stage)];
}

bool StageTimings::ran(Stage stage) const {
  const std::lock_guard lock(mutex_);
  return ran_[static_cast<std::size_t>(stage)];
}

double StageTimings::total_seconds() const {
  const std::lock_guard lock(mutex_);
  return std::accumulate(seconds_.begin(), seconds_.end(), 0.0);
}

StageTimer::StageTimer(StageTimings* timings, Stage stage)
    : timings_(timings), stage_(stage), start_(std::chrono::steady_clock::now()) {}

void StageTimer::next(Stage stage) {
  if (!timings_) return;
  const auto now = std::chrono::steady_clock::now();
  timings_->add(stage_, std::chrono::duration<double>(now - start_).count());
  stage_ = stage;
  start_ = now;
}

void StageTimer::stop() {
  if (!timings_) return;
  timings_->add(stage_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  timings_ = nullptr;
}

std::string format_stage_timings(const StageTimings& timings, double wall_seconds, const std::string& label) {
  std::string text = label + " (wall-clock seconds):\n";
  char line[160];
  for (std::size_t s = 0; s < kNumStages; ++s) {
    const Stage stage = static_cast<Stage>(s);
    if (!timings.ran(stage)) continue;
    const double seconds = timings.seconds(stage);
    std::snprintf(line, sizeof line, "  %-24s %9.3f s %6.1f%%\n", stage_name(stage).c_str(), seconds,
                  wall_seconds > 0 ? 100.0 * seconds / wall_seconds : 0.0);
    text += line;
  }
  const double other = wall_seconds - timings.total_seconds();
  if (other >= 0) {
    std::snprintf(line, sizeof line, "  %-24s %9.3f s %6.1f%%\n", "other", other,
                  wall_seconds > 0 ? 100.0 * other / wall_seconds : 0.0);
    text += line;
  }
  std::snprintf(line, sizeof line, "  %-24s %9.3f s\n", "total", wall_seconds);
  text += line;
  return text;
}

}  // namespace patchseg
