#include "pipeline/training_run.hpp"

#include <catch2/catch.hpp>

namespace patchseg::pipeline {

TEST_CASE("A run from a trained model starts at the fine-tuning learning rate", "[training_run]") {
  TrainingRunOptions fresh;
  apply_recipe(fresh);
  CHECK(fresh.lr_start == kCpuRecipe.lr_start);

  TrainingRunOptions tuned;
  tuned.init = "model.psm";
  apply_recipe(tuned);
  CHECK(tuned.lr_start == kFineTuningLrStart);
  CHECK(tuned.lr_end == kCpuRecipe.lr_end);

  TrainingRunOptions given;
  given.init = "model.psm";
  given.lr_start = 5e-4;
  apply_recipe(given);
  CHECK(given.lr_start == 5e-4);
}

}  // namespace patchseg::pipeline
