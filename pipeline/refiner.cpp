#include "pipeline/refiner.hpp"

#include <filesystem>

#include "host/core/error.hpp"
#include "nn/predict.hpp"

namespace patchseg::pipeline {

DeviceRefinerInputs::DeviceRefinerInputs(cl::DeviceContext& context, const RefinerInputs& in)
    : features(context, nn::Shape{in.vertices, in.features, 1, 1}, in.values),
      basis(context, nn::Shape{in.vertices, in.eigenpairs, 1, 1}, in.basis),
      eigenvalues(context, nn::Shape{in.eigenpairs, 1, 1, 1}, in.eigenvalues),
      mass(context, nn::Shape{in.vertices, 1, 1, 1}, in.mass) {}

RefinerInputOptions refiner_inputs_of(const nn::DiffusionNetCheckpoint& checkpoint, const std::string& path) {
  RefinerInputOptions inputs;
  try {
    inputs = refiner_input_options(nlohmann::json::parse(checkpoint.training.inputs));
    if (refiner_feature_count(inputs) != checkpoint.model.input_features ||
        inputs.classes != checkpoint.model.classes) {
      throw Error("inputs " + checkpoint.training.inputs + " do not match " + nn::describe(checkpoint.model));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("refiner inputs are not JSON: ") + e.what());
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    throw InputError(path, e.what());
  }
  return inputs;
}

void check_refiner_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "no such refiner (train one with patchseg refine train)");
}

Refiner::Refiner(cl::DeviceContext& context, const std::string& path) : context_(&context) {
  check_refiner_file(path);
  const nn::DiffusionNetCheckpoint checkpoint = nn::read_diffusion_net(path);
  inputs_ = refiner_inputs_of(checkpoint, path);
  model_ = std::make_unique<nn::DiffusionNet>(context, checkpoint.model);
  nn::restore_diffusion_net(checkpoint, path, *model_, nullptr);
}

Refiner::~Refiner() = default;

VertexProbabilities Refiner::refine(const TriangleMesh& body, const VertexProbabilities& probabilities) {
  const DeviceRefinerInputs in(*context_, refiner_inputs(body, probabilities, inputs_));
  model_->set_operator(in.basis, in.eigenvalues, in.mass);
  const std::vector<float> logits = model_->forward(in.features, nn::Mode::kEval).download();
  return VertexProbabilities(nn::softmax_rows(logits, inputs_.classes), inputs_.classes);
}

}  // namespace patchseg::pipeline
