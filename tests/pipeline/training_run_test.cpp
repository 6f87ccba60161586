#include "pipeline/training_run.hpp"

#include <catch2/catch.hpp>

#include "host/core/error.hpp"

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

TEST_CASE("An unknown recipe or architecture is a usage error", "[training_run]") {
  TrainingRunOptions recipe;
  recipe.recipe = "fast";
  CHECK_THROWS_AS(apply_recipe(recipe), UsageError);

  TrainingRunOptions arch;
  arch.arch = "alexnet";
  CHECK_THROWS_WITH(apply_recipe(arch), Catch::Contains("vgg16 or resnet50"));
  CHECK_THROWS_AS(apply_recipe(arch), UsageError);

  TrainingRunOptions residual;
  residual.arch = "resnet50";
  apply_recipe(residual);
  CHECK(residual.arch == "resnet50");
}

}  // namespace patchseg::pipeline
