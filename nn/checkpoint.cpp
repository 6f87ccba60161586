#include "nn/checkpoint.hpp"

#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include <new>
#include <nlohmann/json.hpp>

#include "host/core/binary_container.hpp"
#include "host/core/error.hpp"
#include "host/core/json_integer.hpp"
#include "host/core/json_problem.hpp"

namespace patchseg::nn {

namespace {

using nlohmann::json;

constexpr const char* kFormatName = "patchseg-checkpoint";

// Version 1 keeps each tensor's offset and count in its "tensors" entry.
std::vector<ContainerArray> version1_arrays(const json& header, std::uint64_t /*payload_bytes*/) {
  std::vector<ContainerArray> arrays;
  for (const json& t : header.at("tensors")) {
    ContainerArray a;
    a.name = t.at("name").get<std::string>();
    if (t.at("dtype").get<std::string>() != "float32")
      throw Error("tensor " + a.name + " has unsupported dtype " + t.at("dtype").dump());
    a.type = ContainerElement::kFloat32;
    a.offset = json_integer_at<std::uint64_t>(t, "offset");
    a.count = json_integer_at<std::uint64_t>(t, "count");
    arrays.push_back(std::move(a));
  }
  return arrays;
}

const ContainerFormat& checkpoint_format() {
  static const ContainerFormat format{
      {'P', 'S', 'G', 'C', 'K', 'P', 'T', '\0'}, "checkpoint", kCheckpointVersion, version1_arrays};
  return format;
}

json model_to_json(const NetworkOptions& o, std::uint64_t training_steps) {
  const bool vgg16 = o.architecture == Architecture::kVgg16;
  json j = {{"architecture", architecture_name(o.architecture)},
            {"configuration", vgg16 ? "D" : "bottleneck 3-4-6-3"},
            {"input_channels", o.input_channels},
            {"input_size", o.input_size},
            {"classes", o.classes},
            {"width", o.width},
            {"batch_norm", o.batch_norm},
            {"batch_norm_eps", o.batch_norm_options.eps},
            {"batch_norm_momentum", o.batch_norm_options.momentum},
            {"head_hidden", head_hidden_width(o)},
            {"dropout", o.dropout},
            {"seed", o.seed},
            {vgg16 ? "conv_channels" : "stage_channels", layer_widths(o)},
            {"training_steps", training_steps}};
  if (vgg16) j["pools"] = o.pools;
  return j;
}

NetworkOptions model_from_json(const json& j) {
  NetworkOptions o;
  // Every file so far names it; one without it is taken for the first network.
  o.architecture = parse_architecture(j.value("architecture", std::string("vgg16")));
  o.input_channels = json_integer_at<int>(j, "input_channels");
  o.input_size = json_integer_at<int>(j, "input_size");
  o.classes = json_integer_at<int>(j, "classes");
  o.width = j.at("width").get<double>();
  o.batch_norm = j.at("batch_norm").get<bool>();
  o.batch_norm_options.eps = j.at("batch_norm_eps").get<float>();
  o.batch_norm_options.momentum = j.at("batch_norm_momentum").get<float>();
  if (o.architecture == Architecture::kVgg16) o.pools = json_integer_at<int>(j, "pools");
  o.head_hidden = json_integer_at<int>(j, "head_hidden");
  o.dropout = j.at("dropout").get<float>();
  o.seed = json_integer_at<std::uint64_t>(j, "seed");
  return o;
}

json training_to_json(const TrainingState& t) {
  return {{"epoch", t.epoch},
          {"epochs", t.epochs},
          {"optimizer_steps", t.optimizer_steps},
          {"samples_seen", t.samples_seen},
          {"sampler_rng", t.sampler_rng},
          {"learning_rate",
           {{"schedule", schedule_kind_name(t.schedule.kind)},
            {"start", t.schedule.start},
            {"end", t.schedule.end},
            {"next_epoch", t.epoch},
            {"next_rate", t.epoch < t.epochs ? t.schedule.rate(t.epoch, t.epochs) : 0.0}}},
          {"sgd", {{"momentum", t.sgd.momentum}, {"weight_decay", t.sgd.weight_decay}}},
          {"batch_size", t.batch_size},
          {"samples_per_class", t.samples_per_class},
          {"seed", t.seed},
          {"mirror_probability", t.mirror_probability},
          {"last_loss", t.last_loss},
          {"last_accuracy", t.last_accuracy},
          {"inputs", t.inputs}};
}

TrainingState training_from_json(const json& j) {
  TrainingState t;
  t.epoch = json_integer_at<int>(j, "epoch");
  t.epochs = json_integer_at<int>(j, "epochs");
  t.optimizer_steps = json_integer_at<std::uint64_t>(j, "optimizer_steps");
  t.samples_seen = json_integer_at<std::uint64_t>(j, "samples_seen");
  t.sampler_rng = j.at("sampler_rng").get<std::string>();
  const json& lr = j.at("learning_rate");
  t.schedule.kind = parse_schedule_kind(lr.at("schedule").get<std::string>());
  t.schedule.start = lr.at("start").get<double>();
  t.schedule.end = lr.at("end").get<double>();
  t.sgd.momentum = j.at("sgd").at("momentum").get<float>();
  t.sgd.weight_decay = j.at("sgd").at("weight_decay").get<float>();
  t.batch_size = json_integer_at<int>(j, "batch_size");
  t.samples_per_class = json_integer_at<int>(j, "samples_per_class");
  t.seed = json_integer_at<std::uint64_t>(j, "seed");
  t.mirror_probability = j.value("mirror_probability", 0.0);
  t.last_loss = j.at("last_loss").get<double>();
  t.last_accuracy = j.at("last_accuracy").get<double>();
  t.inputs = j.value("inputs", std::string());
  return t;
}

std::string channels_str(const std::vector<int>& c) {
  std::string s;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(c[i]);
  }
  return s;
}

}  // namespace

const CheckpointTensor* Checkpoint::find(const std::string& name) const {
  for (const CheckpointTensor& t : tensors)
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<std::string> architecture_differences(const NetworkOptions& c, const NetworkOptions& m) {
  std::vector<std::string> d;
  auto differ = [&d](const std::string& field, const auto& a, const auto& b) {
    if (a == b) return;
    std::ostringstream s;
    s << std::boolalpha << field << " " << a << " in the checkpoint, " << b << " in the model";
    d.push_back(s.str());
  };
  differ("architecture", architecture_name(c.architecture), architecture_name(m.architecture));
  if (!d.empty()) return d;  // the other fields of two architectures do not compare
  differ("input_channels", c.input_channels, m.input_channels);
  differ("input_size", c.input_size, m.input_size);
  differ("classes", c.classes, m.classes);
  differ("width", c.width, m.width);
  differ("batch_norm", c.batch_norm, m.batch_norm);
  if (c.architecture == Architecture::kVgg16) differ("pools", c.pools, m.pools);
  differ("head_hidden", head_hidden_width(c), head_hidden_width(m));
  differ(c.architecture == Architecture::kVgg16 ? "conv_channels" : "stage_channels", channels_str(layer_widths(c)),
         channels_str(layer_widths(m)));
  return d;
}

Checkpoint capture_checkpoint(Network& model, const Sgd* sgd, const TrainingState& training) {
  Checkpoint c;
  c.model = model.options();
  c.model_training_steps = model.training_steps();
  c.training = training;
  for (const Network::NamedTensor& t : model.state_tensors()) {
    c.tensors.push_back({t.name, t.tensor->shape(), t.tensor->download()});
  }
  if (sgd != nullptr) {
    for (const auto& [name, p] : model.named_parameters()) {
      if (!sgd->has_velocity(*p)) continue;
      const Tensor& v = sgd->velocity(*p);
      c.tensors.push_back({name + ".velocity", v.shape(), v.download()});
    }
  }
  return c;
}

void write_checkpoint(const std::string& path, const Checkpoint& checkpoint) {
  json tensors = json::array();
  for (const CheckpointTensor& t : checkpoint.tensors) {
    if (t.values.size() != t.shape.count()) {
      throw Error("checkpoint " + path + ": tensor " + t.name + " of shape " + t.shape.str() + " has " +
                  std::to_string(t.values.size()) + " values");
    }
    tensors.push_back({{"name", t.name}, {"shape", {t.shape.n, t.shape.c, t.shape.h, t.shape.w}}});
  }
  json header = {{"format", kFormatName},
                 {"model", model_to_json(checkpoint.model, checkpoint.model_training_steps)},
                 {"training", training_to_json(checkpoint.training)},
                 {"tensors", std::move(tensors)}};
  BinaryContainerWriter writer(std::move(header));
  for (const CheckpointTensor& t : checkpoint.tensors) writer.add_array(t.name, t.values.data(), t.values.size());
  writer.write(path, checkpoint_format());
}

Checkpoint read_checkpoint(const std::string& path) {
  const BinaryContainer file = BinaryContainer::read(path, checkpoint_format());
  Checkpoint c;
  try {
    const json& header = file.header();
    if (header.at("format").get<std::string>() != kFormatName) {
      throw Error("header format is not " + std::string(kFormatName));
    }
    c.model = model_from_json(header.at("model"));
    c.model_training_steps = json_integer_at<std::uint64_t>(header.at("model"), "training_steps");
    c.training = training_from_json(header.at("training"));
    for (const json& t : header.at("tensors")) {
      CheckpointTensor tensor;
      tensor.name = t.at("name").get<std::string>();
      const json& shape = t.at("shape");
      if (!shape.is_array() || shape.size() != 4) throw Error("tensor " + tensor.name + " does not have 4 dimensions");
      const std::string dimension = "a dimension of tensor " + tensor.name;
      tensor.shape = {json_integer<int>(shape[0], dimension), json_integer<int>(shape[1], dimension),
                      json_integer<int>(shape[2], dimension), json_integer<int>(shape[3], dimension)};
      // Negative dimensions could multiply (mod 2^64) to a plausible count.
      if (tensor.shape.n < 0 || tensor.shape.c < 0 || tensor.shape.h < 0 || tensor.shape.w < 0)
        throw Error("tensor " + tensor.name + " has a negative dimension: " + shape.dump());
      const ContainerArray* array = file.find(tensor.name);
      if (array == nullptr) throw Error("tensor " + tensor.name + " has no array in the payload");
      if (array->count != tensor.shape.count()) {
        throw Error("tensor " + tensor.name + " of shape " + shape.dump() + " has " + std::to_string(array->count) +
                    " values in the payload");
      }
      tensor.values = file.float_array(tensor.name);
      c.tensors.push_back(std::move(tensor));
    }
  } catch (const InputError&) {
    throw;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed checkpoint header: ") + json_problem(e));
  } catch (const Error& e) {
    throw InputError(path, std::string("malformed checkpoint header: ") + e.what());
  } catch (const std::bad_alloc&) {
    throw InputError(path, "not enough memory to read the checkpoint's tensors");
  }
  return c;
}

void restore_checkpoint(const Checkpoint& checkpoint, const std::string& path, Network& model, Sgd* sgd) {
  const std::vector<std::string> diff = architecture_differences(checkpoint.model, model.options());
  if (!diff.empty()) {
    std::string message = "checkpoint architecture (" + describe(checkpoint.model) + ") does not match the model (" +
                          describe(model.options()) + "): ";
    for (std::size_t i = 0; i < diff.size(); ++i) message += (i ? "; " : "") + diff[i];
    throw InputError(path, message);
  }
  // Check every tensor before changing anything.
  const std::vector<Network::NamedTensor> state = model.state_tensors();
  for (const Network::NamedTensor& t : state) {
    const CheckpointTensor* c = checkpoint.find(t.name);
    if (c == nullptr) throw InputError(path, "checkpoint lacks tensor " + t.name);
    if (!(c->shape == t.tensor->shape())) {
      throw InputError(path, "tensor " + t.name + " is " + c->shape.str() + " in the checkpoint, " +
                                 t.tensor->shape().str() + " in the model");
    }
  }
  const auto named = model.named_parameters();
  if (sgd != nullptr) {
    for (const auto& [name, p] : named) {
      const CheckpointTensor* v = checkpoint.find(name + ".velocity");
      if (v != nullptr && !(v->shape == p->value.shape())) {
        throw InputError(path, "velocity of " + name + " is " + v->shape.str() + " in the checkpoint, " +
                                   p->value.shape().str() + " in the model");
      }
    }
  }
  for (const Network::NamedTensor& t : state) t.tensor->upload(checkpoint.find(t.name)->values);
  if (sgd != nullptr) {
    for (const auto& [name, p] : named) {
      if (const CheckpointTensor* v = checkpoint.find(name + ".velocity")) sgd->set_velocity(*p, v->values);
    }
  }
  model.set_training_steps(checkpoint.model_training_steps);
}

void save_checkpoint(const std::string& path, Network& model, const Sgd* sgd, const TrainingState& training) {
  write_checkpoint(path, capture_checkpoint(model, sgd, training));
}

TrainingState load_checkpoint(const std::string& path, Network& model, Sgd* sgd) {
  const Checkpoint c = read_checkpoint(path);
  restore_checkpoint(c, path, model, sgd);
  return c.training;
}

}  // namespace patchseg::nn
