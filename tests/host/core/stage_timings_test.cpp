#include "host/core/stage_timings.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

using patchseg::Stage;
using patchseg::StageTimer;
using patchseg::StageTimings;

TEST_CASE("stage timings sum what each stage adds, from any thread", "[core][timings]") {
  StageTimings timings;
  CHECK_FALSE(timings.ran(Stage::kSpectrum));
  std::thread other([&] {
    for (int i = 0; i < 1000; ++i) timings.add(Stage::kPatches, 0.001);
  });
  for (int i = 0; i < 1000; ++i) timings.add(Stage::kPatches, 0.002);
  other.join();
  timings.add(Stage::kSpectrum, 0.0);
  CHECK(timings.ran(Stage::kSpectrum));
  CHECK_FALSE(timings.ran(Stage::kNetwork));
  CHECK(timings.seconds(Stage::kPatches) == Approx(3.0));
  CHECK(timings.total_seconds() == Approx(3.0));
}

TEST_CASE("a stage timer adds its span to one stage, then to the next", "[core][timings]") {
  StageTimings timings;
  {
    StageTimer timer(&timings, Stage::kRead);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    timer.next(Stage::kWrite);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  CHECK(timings.seconds(Stage::kRead) >= 0.019);
  CHECK(timings.seconds(Stage::kWrite) >= 0.009);
  CHECK(timings.seconds(Stage::kRead) < timings.total_seconds());
  StageTimer untimed(nullptr, Stage::kRead);  // records nothing, and does not crash
  untimed.next(Stage::kWrite);
  untimed.stop();
}

TEST_CASE("the timings table lists the stages that ran, in pipeline order, and the rest", "[core][timings]") {
  StageTimings timings;
  timings.add(Stage::kNetwork, 1.5);
  timings.add(Stage::kRead, 0.25);
  const std::string table = patchseg::format_stage_timings(timings, 2.0, "segment timings");
  CHECK(table ==
        "segment timings (wall-clock seconds):\n"
        "  reading and validation       0.250 s   12.5%\n"
        "  network                      1.500 s   75.0%\n"
        "  other                        0.250 s   12.5%\n"
        "  total                        2.000 s\n");
  CHECK(patchseg::stage_name(Stage::kPatches) == "geodesics and patches");
}
