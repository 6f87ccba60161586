#pragma once
// Wall-clock seconds spent in each stage of segmenting or preprocessing a
// mesh, for `--timings`: the steps time themselves into a StageTimings handed
// down as an option (a null pointer records nothing), summed over every time
// a stage runs (over the meshes of a dataset, over vertex chunks).

#include <array>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace patchseg {

// The stages, in the order a mesh goes through them.
enum class Stage {
  kRead,              // reading the file, validation, the body (and labels)
  kSetup,             // the model checkpoint and the OpenCL device
  kSimplify,          // quadric simplification to the vertex budget
  kSpectrum,          // Laplace-Beltrami operator and eigenpairs
  kDescriptors,       // WKS, SI-HKS, curvatures, normalization, the flow field
  kAgd,               // average geodesic distance (exact geodesics from the sources)
  kPatches,           // per vertex: geodesics to the patch radius, the patch and its disk test
  kMaps,              // per vertex: harmonic or polar map, flow alignment
  kGridMaps,          // per vertex: the grid cells over the map, on the host
  kRaster,            // grid maps and descriptors -> the network's input tensor (and the
                      // grid cells themselves when found on the device)
  kNetwork,           // VGG16 forward passes and softmax
  kSmoothingAndVote,  // class prior, probability smoothing, the face vote, left-out parts
  kWrite,             // output files (mesh, labels, picture, page; cache entries)
};
inline constexpr std::size_t kNumStages = static_cast<std::size_t>(Stage::kWrite) + 1;

// "reading and validation", "spectrum", ...
std::string stage_name(Stage stage);

class StageTimings {
 public:
  // Adds `seconds` to `stage`; may be called from several threads.
  void add(Stage stage, double seconds);
  double seconds(Stage stage) const;
  // Whether anything was added to the stage.
  bool ran(Stage stage) const;
  double total_seconds() const;

 private:
  mutable std::mutex mutex_;
  std::array<double, kNumStages> seconds_{};
  std::array<bool, kNumStages> ran_{};
};

// Adds the wall-clock time from construction to destruction (or to stop())
// to one stage of `timings`; next() ends that stage and starts another. Does
// nothing when `timings` is null.
class StageTimer {
 public:
  StageTimer(StageTimings* timings, Stage stage);
  ~StageTimer() { stop(); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;
  void next(Stage stage);
  void stop();

 private:
  StageTimings* timings_;
  Stage stage_;
  std::chrono::steady_clock::time_point start_;
};

// One line per stage that ran: name, seconds, share of `wall_seconds`;
// then what no stage accounts for (left out when stages timed on several
// threads at once sum to more than the wall time) and the wall time. `label`
// heads the table, e.g. "segment timings".
std::string format_stage_timings(const StageTimings& timings, double wall_seconds, const std::string& label);

}  // namespace patchseg
