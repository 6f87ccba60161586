// The model-inputs record a checkpoint carries: written by the pipeline,
// read back into preprocess options, and refused when missing or malformed.

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "host/core/error.hpp"
#include "pipeline/model_inputs.hpp"
#include "pipeline/preprocess_cache.hpp"
#include "tests/nn/training_test_support.hpp"

using namespace patchseg::pipeline;

TEST_CASE("a model's inputs record gives back its preprocess options, and a missing or malformed one fails",
          "[pipeline][model_inputs]") {
  MeshInputOptions options;
  options.grids.patch.area_divisor = 50;
  options.grids.grid.resolution = 32;
  options.descriptors.normalization.mode = patchseg::NormalizationMode::robust;
  patchseg::nn::Checkpoint checkpoint;
  checkpoint.model = patchseg::nn::testing::tiny_vgg16();
  const std::vector<std::string> channels(checkpoint.model.input_channels, "wks");
  const auto record = [&](const std::vector<std::string>& names) {
    return describe_model_inputs(preprocess_fingerprint(options), names);
  };
  const auto check_fails = [&](const std::string& message_part) {
    INFO("expected: " << message_part);
    try {
      model_inputs(checkpoint, "m.psm");
      FAIL("a bad inputs record was accepted");
    } catch (const patchseg::InputError& e) {
      INFO("message: " << e.what());
      CHECK(e.path() == "m.psm");
      CHECK(std::string(e.what()).find(message_part) != std::string::npos);
    }
  };

  SECTION("round trip") {
    checkpoint.training.inputs = record(channels);
    const ModelInputs inputs = model_inputs(checkpoint, "m.psm");
    CHECK(preprocess_fingerprint(inputs.options) == preprocess_fingerprint(options));
    CHECK(inputs.channel_names == channels);
  }
  SECTION("none") { check_fails("carries no preprocess options"); }
  SECTION("not JSON") {
    checkpoint.training.inputs = "{\"preprocess\": ";
    check_fails("malformed inputs record");
  }
  SECTION("a channel more than the model reads") {
    std::vector<std::string> more = channels;
    more.push_back("agd");
    checkpoint.training.inputs = record(more);
    check_fails("disagrees with the model's input shape");
  }
  SECTION("another grid resolution") {
    options.grids.grid.resolution = 16;
    checkpoint.training.inputs = record(channels);
    check_fails("disagrees with the model's input shape");
  }
}
