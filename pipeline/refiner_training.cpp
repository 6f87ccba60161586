#include "pipeline/refiner_training.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>

#include "host/core/error.hpp"
#include "host/core/file_context.hpp"
#include "host/dataset/dataset_index.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "host/descriptors/npy_reader.hpp"
#include "nn/diffusion_net_checkpoint.hpp"
#include "nn/layers/weighted_softmax_cross_entropy.hpp"
#include "pipeline/body_mesh.hpp"
#include "pipeline/cache_sample_source.hpp"
#include "pipeline/refiner.hpp"

namespace patchseg::pipeline {
namespace {

// One training or validation mesh on the device.
struct RefinerSample {
  std::string name;
  std::unique_ptr<DeviceRefinerInputs> inputs;
  std::vector<int> labels;  // per body vertex, 0-based
  nn::Tensor weights;       // per body vertex: its area share (0 where unlabelled), sum 1
  std::vector<float> host_weights;
};

// The patch network's probabilities of the body's vertices, from the file's.
VertexProbabilities body_probabilities(const std::string& path, const BodyMesh& body, int input_vertices, int classes) {
  const NpyMatrix m = read_npy_float32(path);
  if (m.rows != static_cast<std::size_t>(input_vertices) || m.cols != static_cast<std::size_t>(classes)) {
    throw InputError(path, "holds " + std::to_string(m.rows) + " x " + std::to_string(m.cols) +
                               " probabilities, the mesh needs " + std::to_string(input_vertices) + " x " +
                               std::to_string(classes) + " (one row per vertex of the mesh file)");
  }
  VertexProbabilities p(body.input_vertex.size(), classes);
  for (std::size_t v = 0; v < body.input_vertex.size(); ++v)
    std::copy_n(m.values.data() + static_cast<std::size_t>(body.input_vertex[v]) * classes, classes, p.row(v));
  return p;
}

RefinerSample make_sample(cl::DeviceContext& context, const DatasetEntry& entry, const std::string& probabilities,
                          const RefinerInputOptions& options) {
  const LabeledMesh labeled = load_labeled_mesh(entry);
  const BodyMesh body = extract_body(labeled.mesh);
  const VertexProbabilities p =
      body_probabilities(probabilities, body, labeled.mesh.input.num_vertices(), options.classes);
  const RefinerInputs in = naming_file(entry.mesh_path, [&] { return refiner_inputs(body.mesh, p, options); });
  RefinerSample s;
  s.name = entry.name;
  s.inputs = std::make_unique<DeviceRefinerInputs>(context, in);
  s.labels.resize(in.vertices);
  s.host_weights = in.mass;
  double total = 0.0;
  for (int v = 0; v < in.vertices; ++v) {
    const int label = labeled.vertex_labels[body.input_vertex[v]];
    s.labels[v] = label >= 1 ? label - 1 : 0;
    if (label < 1) s.host_weights[v] = 0.0f;  // unlabelled: scored nowhere
    total += s.host_weights[v];
  }
  if (total <= 0) throw InputError(entry.mesh_path, "no labelled vertex to train the refiner on");
  for (float& w : s.host_weights) w = static_cast<float>(w / total);
  s.weights = nn::Tensor(context, nn::Shape{in.vertices, 1, 1, 1}, s.host_weights);
  return s;
}

// The share of the sample's area whose most probable class is its label.
double area_accuracy(const RefinerSample& s, const std::vector<float>& probabilities, int classes) {
  double correct = 0.0;
  for (std::size_t v = 0; v < s.labels.size(); ++v) {
    const float* row = probabilities.data() + v * classes;
    if (std::max_element(row, row + classes) - row == s.labels[v]) correct += s.host_weights[v];
  }
  return correct;
}

struct EpochScore {
  double loss = 0, accuracy = 0;
};

}  // namespace

std::string probabilities_path(const std::string& predictions, const std::string& name) {
  return (std::filesystem::path(predictions) / name).string() + ".probabilities.npy";
}

RefinerTrainingResult train_refiner(const RefinerTrainingOptions& o, const RefinerTrainingCallbacks& callbacks) {
  const auto message = [&](const std::string& line) {
    if (callbacks.on_message) callbacks.on_message(line);
  };
  if (std::filesystem::exists(o.out) && !o.resume)
    throw UsageError(o.out + " exists: pass --resume to continue its training, or remove it");
  if (o.resume && !std::filesystem::exists(o.out)) throw InputError(o.out, "no refiner to resume");
  if (!std::filesystem::is_directory(o.predictions))
    throw InputError(o.predictions, "no such predictions folder (patchseg segment --probabilities --out-dir)");
  in_validation_share("", o.validation_fraction, o.validation_offset);  // refuse a bad share before any work

  std::optional<nn::DiffusionNetCheckpoint> resumed;
  RefinerInputOptions inputs = o.inputs;
  nn::DiffusionNetOptions model_options;
  model_options.width = o.width;
  model_options.blocks = o.blocks;
  model_options.classes = inputs.classes;
  model_options.seed = o.seed;
  if (o.resume) {
    resumed = nn::read_diffusion_net(o.out);
    inputs = refiner_inputs_of(*resumed, o.out);
    model_options = resumed->model;
  }
  model_options.input_features = refiner_feature_count(inputs);

  std::vector<DatasetEntry> train_entries, validation_entries;
  RefinerTrainingResult result;
  for (const DatasetEntry& e : split_entries(index_dataset(o.dataset), o.split)) {
    if (!std::filesystem::exists(probabilities_path(o.predictions, e.name))) {
      ++result.skipped_meshes;
      continue;
    }
    (in_validation_share(e.name, o.validation_fraction, o.validation_offset) ? validation_entries : train_entries)
        .push_back(e);
  }
  if (result.skipped_meshes > 0)
    message(std::to_string(result.skipped_meshes) + " meshes of " + o.dataset + " have no probabilities in " +
            o.predictions + " and are left out");
  if (train_entries.empty())
    throw InputError(o.predictions, "no training mesh of " + o.dataset + " (split " + o.split +
                                        ") has a probabilities file here (<name>.probabilities.npy)");

  cl::DeviceContext context = cl::DeviceContext::from_options(o.device);
  std::vector<RefinerSample> train, validation;
  const int total = static_cast<int>(train_entries.size() + validation_entries.size());
  int prepared = 0;
  const auto prepare = [&](const std::vector<DatasetEntry>& entries, std::vector<RefinerSample>& samples) {
    for (const DatasetEntry& e : entries) {
      samples.push_back(make_sample(context, e, probabilities_path(o.predictions, e.name), inputs));
      if (callbacks.on_mesh_prepared) callbacks.on_mesh_prepared(++prepared, total);
    }
  };
  prepare(train_entries, train);
  prepare(validation_entries, validation);
  result.train_meshes = static_cast<int>(train.size());
  result.validation_meshes = static_cast<int>(validation.size());

  nn::DiffusionNet model(context, model_options);
  nn::AdamOptions adam_options;
  adam_options.learning_rate = o.learning_rate;
  nn::DiffusionNetTrainingState state;
  if (resumed) adam_options = resumed->training.adam;
  nn::Adam adam(context, adam_options);
  if (resumed) {
    nn::restore_diffusion_net(*resumed, o.out, model, &adam);
    state = resumed->training;
  }
  state.epochs = o.epochs;
  state.adam = adam_options;
  state.seed = resumed ? resumed->training.seed : o.seed;
  state.inputs = to_json(inputs).dump();
  state.validation_meshes = result.validation_meshes;
  result.first_epoch = state.epoch;
  if (state.epoch >= o.epochs) message(o.out + " has run " + std::to_string(state.epoch) + " epochs already");

  nn::WeightedSoftmaxCrossEntropy loss(context);
  const auto score = [&](RefinerSample& s, nn::Mode mode, EpochScore& sum) {
    model.set_operator(s.inputs->basis, s.inputs->eigenvalues, s.inputs->mass);
    const nn::Tensor& logits = model.forward(s.inputs->features, mode);
    sum.loss += loss.forward(logits, s.labels, s.weights);
    sum.accuracy += area_accuracy(s, loss.probabilities().download(), inputs.classes);
  };
  const auto start = std::chrono::steady_clock::now();
  const int first_epoch = state.epoch;
  for (int epoch = state.epoch; epoch < o.epochs; ++epoch) {
    const auto epoch_start = std::chrono::steady_clock::now();
    std::vector<std::size_t> order(train.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::mt19937_64 rng(state.seed + static_cast<std::uint64_t>(epoch));
    std::shuffle(order.begin(), order.end(), rng);
    EpochScore trained, validated;
    for (const std::size_t i : order) {
      score(train[i], nn::Mode::kTrain, trained);
      model.backward(loss.backward());
      adam.step(model.parameters());
      model.clamp_times();
    }
    for (RefinerSample& s : validation) score(s, nn::Mode::kEval, validated);

    RefinerEpoch report;
    report.epoch = epoch + 1;
    report.epochs = o.epochs;
    report.loss = trained.loss / static_cast<double>(train.size());
    report.accuracy = trained.accuracy / static_cast<double>(train.size());
    report.validated = !validation.empty();
    if (report.validated) {
      report.validation_loss = validated.loss / static_cast<double>(validation.size());
      report.validation_accuracy = validated.accuracy / static_cast<double>(validation.size());
    }
    const auto now = std::chrono::steady_clock::now();
    report.seconds = std::chrono::duration<double>(now - epoch_start).count();
    report.eta_seconds =
        std::chrono::duration<double>(now - start).count() / (epoch + 1 - first_epoch) * (o.epochs - epoch - 1);

    state.epoch = epoch + 1;
    state.adam_steps = adam.steps();
    state.last_loss = report.loss;
    state.last_accuracy = report.accuracy;
    state.validation_loss = report.validation_loss;
    state.validation_accuracy = report.validation_accuracy;
    nn::save_diffusion_net(o.out, model, &adam, state);
    if (epoch == first_epoch) result.first = report;
    result.last = report;
    if (callbacks.on_epoch) callbacks.on_epoch(report);
  }
  return result;
}

}  // namespace patchseg::pipeline
