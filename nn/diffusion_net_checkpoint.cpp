#include "nn/diffusion_net_checkpoint.hpp"

#include <nlohmann/json.hpp>

#include "host/core/binary_container.hpp"
#include "host/core/error.hpp"
#include "host/core/json_problem.hpp"

namespace patchseg::nn {
namespace {

using nlohmann::json;

const ContainerFormat& refiner_format() {
  static const ContainerFormat format{
      {'P', 'S', 'G', 'R', 'E', 'F', 'N', '\0'}, "refiner checkpoint", kDiffusionNetCheckpointVersion, {}};
  return format;
}

json refiner_model_to_json(const DiffusionNetOptions& o) {
  return {{"architecture", "diffusion_net"},
          {"input_features", o.input_features},
          {"width", o.width},
          {"blocks", o.blocks},
          {"classes", o.classes},
          {"min_initial_time", o.min_initial_time},
          {"max_initial_time", o.max_initial_time},
          {"seed", o.seed},
          {"correct_input_probabilities", o.correct_input_probabilities},
          {"probability_floor", o.probability_floor}};
}

DiffusionNetOptions refiner_model_from_json(const json& j) {
  if (j.at("architecture").get<std::string>() != "diffusion_net")
    throw Error("architecture " + j.at("architecture").dump() + " is not diffusion_net");
  DiffusionNetOptions o;
  o.input_features = j.at("input_features").get<int>();
  o.width = j.at("width").get<int>();
  o.blocks = j.at("blocks").get<int>();
  o.classes = j.at("classes").get<int>();
  o.min_initial_time = j.at("min_initial_time").get<float>();
  o.max_initial_time = j.at("max_initial_time").get<float>();
  o.seed = j.at("seed").get<std::uint64_t>();
  o.correct_input_probabilities = j.at("correct_input_probabilities").get<bool>();
  o.probability_floor = j.at("probability_floor").get<float>();
  return o;
}

json refiner_training_to_json(const DiffusionNetTrainingState& t) {
  return {{"epoch", t.epoch},
          {"epochs", t.epochs},
          {"adam",
           {{"learning_rate", t.adam.learning_rate},
            {"beta1", t.adam.beta1},
            {"beta2", t.adam.beta2},
            {"epsilon", t.adam.epsilon},
            {"steps", t.adam_steps}}},
          {"seed", t.seed},
          {"last_loss", t.last_loss},
          {"last_accuracy", t.last_accuracy},
          {"validation_loss", t.validation_loss},
          {"validation_accuracy", t.validation_accuracy},
          {"validation_meshes", t.validation_meshes},
          {"inputs", t.inputs}};
}

DiffusionNetTrainingState refiner_training_from_json(const json& j) {
  DiffusionNetTrainingState t;
  t.epoch = j.at("epoch").get<int>();
  t.epochs = j.at("epochs").get<int>();
  const json& adam = j.at("adam");
  t.adam.learning_rate = adam.at("learning_rate").get<float>();
  t.adam.beta1 = adam.at("beta1").get<float>();
  t.adam.beta2 = adam.at("beta2").get<float>();
  t.adam.epsilon = adam.at("epsilon").get<float>();
  t.adam_steps = adam.at("steps").get<std::uint64_t>();
  t.seed = j.at("seed").get<std::uint64_t>();
  t.last_loss = j.at("last_loss").get<double>();
  t.last_accuracy = j.at("last_accuracy").get<double>();
  t.validation_loss = j.at("validation_loss").get<double>();
  t.validation_accuracy = j.at("validation_accuracy").get<double>();
  t.validation_meshes = j.at("validation_meshes").get<int>();
  t.inputs = j.at("inputs").get<std::string>();
  return t;
}

}  // namespace

void save_diffusion_net(const std::string& path, DiffusionNet& model, const Adam* adam,
                        const DiffusionNetTrainingState& training) {
  // Downloaded first: the writer keeps pointers to the values until write().
  std::vector<std::pair<std::string, std::vector<float>>> arrays;
  json tensors = json::array();
  for (const auto& [name, p] : model.named_parameters()) {
    const Shape s = p->value.shape();
    tensors.push_back({{"name", name}, {"shape", {s.n, s.c, s.h, s.w}}});
    arrays.emplace_back(name, p->value.download());
    if (adam != nullptr && adam->steps() > 0) {
      Adam::Moments moments = adam->moments(*p);
      arrays.emplace_back(name + ".adam_mean", std::move(moments.mean));
      arrays.emplace_back(name + ".adam_square", std::move(moments.square));
    }
  }
  BinaryContainerWriter writer({{"format", "patchseg-refiner"},
                                {"model", refiner_model_to_json(model.options())},
                                {"training", refiner_training_to_json(training)},
                                {"tensors", tensors}});
  for (const auto& [name, values] : arrays) writer.add_array(name, values.data(), values.size());
  writer.write(path, refiner_format());
}

DiffusionNetCheckpoint read_diffusion_net(const std::string& path) {
  const BinaryContainer container = BinaryContainer::read(path, refiner_format());
  DiffusionNetCheckpoint checkpoint;
  try {
    const json& header = container.header();
    checkpoint.model = refiner_model_from_json(header.at("model"));
    checkpoint.training = refiner_training_from_json(header.at("training"));
  } catch (const json::exception& e) {
    throw InputError(path, "malformed refiner header: " + json_problem(e));
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    throw InputError(path, std::string("malformed refiner header: ") + e.what());
  }
  for (const ContainerArray& a : container.arrays()) checkpoint.tensors[a.name] = container.float_array(a.name);
  return checkpoint;
}

void restore_diffusion_net(const DiffusionNetCheckpoint& checkpoint, const std::string& path, DiffusionNet& model,
                           Adam* adam) {
  const DiffusionNetOptions& have = checkpoint.model;
  const DiffusionNetOptions& want = model.options();
  if (have.input_features != want.input_features || have.width != want.width || have.blocks != want.blocks ||
      have.classes != want.classes || have.correct_input_probabilities != want.correct_input_probabilities) {
    throw InputError(path,
                     "refiner architecture (" + describe(have) + ") does not match the model (" + describe(want) + ")");
  }
  const auto named = model.named_parameters();
  const auto values = [&](const std::string& name, std::size_t count, bool required) -> const std::vector<float>* {
    const auto it = checkpoint.tensors.find(name);
    if (it == checkpoint.tensors.end()) {
      if (required) throw InputError(path, "refiner checkpoint has no tensor " + name);
      return nullptr;
    }
    if (it->second.size() != count)
      throw InputError(path, "refiner tensor " + name + " has " + std::to_string(it->second.size()) +
                                 " values, the model " + std::to_string(count));
    return &it->second;
  };
  // Every check before any change.
  for (const auto& [name, p] : named) values(name, p->value.size(), true);
  const bool moments = adam != nullptr && checkpoint.training.adam_steps > 0;
  if (moments) {
    for (const auto& [name, p] : named) {
      values(name + ".adam_mean", p->value.size(), true);
      values(name + ".adam_square", p->value.size(), true);
    }
  }
  for (const auto& [name, p] : named) p->value.upload(*values(name, p->value.size(), true));
  if (moments) {
    for (const auto& [name, p] : named) {
      adam->set_moments(*p, {*values(name + ".adam_mean", p->value.size(), true),
                             *values(name + ".adam_square", p->value.size(), true)});
    }
    adam->set_steps(checkpoint.training.adam_steps);
  }
}

}  // namespace patchseg::nn
