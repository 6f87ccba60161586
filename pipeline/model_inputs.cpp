#include "pipeline/model_inputs.hpp"

#include <nlohmann/json.hpp>

#include "host/core/error.hpp"
#include "host/core/json_problem.hpp"
#include "pipeline/preprocess_cache.hpp"

namespace patchseg::pipeline {

std::string describe_model_inputs(const std::string& fingerprint, const std::vector<std::string>& channel_names) {
  return nlohmann::json{{"preprocess", nlohmann::json::parse(fingerprint)}, {"channels", channel_names}}.dump();
}

ModelInputs model_inputs(const nn::Checkpoint& checkpoint, const std::string& path) {
  if (checkpoint.training.inputs.empty()) {
    throw InputError(path, "the model carries no preprocess options (train it with patchseg train)");
  }
  ModelInputs inputs;
  try {
    const nlohmann::json record = nlohmann::json::parse(checkpoint.training.inputs);
    inputs.options = mesh_input_options_from_fingerprint(record.at("preprocess").dump());
    inputs.channel_names = record.at("channels").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed inputs record: ") + json_problem(e));
  } catch (const Error& e) {
    throw InputError(path, e.what());
  }
  if (static_cast<int>(inputs.channel_names.size()) != checkpoint.model.input_channels ||
      inputs.options.grids.grid.resolution != checkpoint.model.input_size) {
    throw InputError(path, "its inputs record disagrees with the model's input shape");
  }
  return inputs;
}

}  // namespace patchseg::pipeline
