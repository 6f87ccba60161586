#include "pipeline/training_run.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string_view>

#include "host/cl/device_context.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/json_problem.hpp"
#include "host/render/curve_plot.hpp"
#include "host/render/png_writer.hpp"
#include "host/render/text.hpp"
#include "nn/checkpoint.hpp"
#include "pipeline/cache_sample_source.hpp"
#include "pipeline/model_inputs.hpp"

namespace patchseg::pipeline {
namespace {

namespace fs = std::filesystem;

struct RunFiles {
  explicit RunFiles(const std::string& out)
      : folder(out),
        checkpoint(folder / "checkpoint.psm"),
        model(folder / "model.psm"),
        best(folder / "best.json"),
        log(folder / "log.csv"),
        curves(folder / "curves.png"),
        record(folder / "run.json") {}
  fs::path folder, checkpoint, model, best, log, curves, record;
};

nlohmann::json read_run_record(const fs::path& path) {
  std::ifstream in(path);
  if (!in)
    throw InputError(path.string(),
                     "cannot read it (is " + path.parent_path().string() + " a patchseg train --out folder?)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("malformed: ") + json_problem(e));
  }
}

void write_curves(const RunFiles& files) {
  std::vector<double> loss, accuracy, validation_loss, validation_accuracy;
  const double missing = std::numeric_limits<double>::quiet_NaN();
  for (const nn::EpochRecord& r : nn::read_training_log(files.log.string())) {
    loss.push_back(r.loss);
    accuracy.push_back(r.accuracy);
    validation_loss.push_back(r.validated ? r.validation_loss : missing);
    validation_accuracy.push_back(r.validated ? r.validation_accuracy : missing);
  }
  const Rgb train{31, 119, 180}, validation{214, 39, 40};
  CurvePanel loss_panel{{{loss, train, "loss, training"}, {validation_loss, validation, "loss, validation"}},
                        "Loss",
                        "epoch",
                        "cross-entropy loss (log scale)",
                        false,
                        true};
  CurvePanel accuracy_panel{
      {{accuracy, train, "accuracy, training"}, {validation_accuracy, validation, "accuracy, validation"}},
      "Accuracy",
      "epoch",
      "share of samples right",
      true,
      false};
  write_png(plot_curves({loss_panel, accuracy_panel}), files.curves.string());
}

// `word` as one POSIX shell word: single-quoted unless it is plain.
std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) ||
           std::string_view("_./:=+-,@%").find(ch) != std::string_view::npos;
  });
  if (plain) return word;
  std::string quoted = "'";
  for (const char ch : word) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return quoted + "'";
}

std::vector<std::string> names(const std::vector<CacheEntry>& entries) {
  std::vector<std::string> n;
  for (const CacheEntry& e : entries) n.push_back(e.name);
  return n;
}

// The epoch model.psm holds, kept in best.json across resumes.
struct BestEpoch {
  int epoch = -1;
  double accuracy = -1.0;
};

BestEpoch read_best(const fs::path& path) {
  BestEpoch b;
  std::ifstream in(path);
  if (!in) return b;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    b.epoch = j.at("epoch").get<int>();
    if (j.contains("validation_accuracy")) b.accuracy = j.at("validation_accuracy").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("malformed: ") + json_problem(e));
  }
  return b;
}

// init: the checkpoint to start from. Its architecture is the run's (an
// arch or width given must agree).
nn::Checkpoint read_initial_model(TrainingRunOptions& options) {
  nn::Checkpoint initial = nn::read_checkpoint(options.init);
  const std::string arch = nn::architecture_name(initial.model.architecture);
  if (!options.arch.empty() && options.arch != arch)
    throw InputError(options.init, "the model is a " + arch + ", --arch " + options.arch + " was given");
  options.arch = arch;
  if (options.width != 0 && options.width != initial.model.width) {
    std::ostringstream message;
    message << "the model has width " << initial.model.width << ", --width " << options.width << " was given";
    throw InputError(options.init, message.str());
  }
  options.width = initial.model.width;
  options.batch_norm = initial.model.batch_norm;
  return initial;
}

// The training meshes of every cache, pooled; all made with the same
// preprocess options (and with the options `initial` was trained on).
std::vector<CacheEntry> pooled_training_meshes(const TrainingRunOptions& options, const nn::Checkpoint* initial,
                                               const TrainingRunCallbacks& callbacks) {
  std::vector<CacheEntry> pooled;
  for (const std::string& cache : options.caches) {
    if (callbacks.on_message) callbacks.on_message("reading " + cache + "/train");
    std::vector<CacheEntry> entries = read_cache_split(cache, "train");
    if (!pooled.empty() && entries.front().fingerprint != pooled.front().fingerprint) {
      throw InputError(cache, "made with other preprocess options than " + options.caches.front() +
                                  " (preprocess every cache with the same options)");
    }
    std::move(entries.begin(), entries.end(), std::back_inserter(pooled));
  }
  if (initial && preprocess_fingerprint(model_inputs(*initial, options.init).options) != pooled.front().fingerprint) {
    throw InputError(options.caches.front(), "made with other preprocess options than " + options.init +
                                                 " was trained on (make the cache with preprocess --like " +
                                                 options.init + ")");
  }
  return pooled;
}

// " (rank 0 of 4)" for a data-parallel run.
std::string ranks_text(const nn::Communicator* communicator) {
  if (communicator == nullptr || communicator->size() == 1) return "";
  return " (rank 0 of " + std::to_string(communicator->size()) + ")";
}

std::string describe_epoch(const nn::EpochRecord& r, int epochs) {
  std::ostringstream line;
  line << "epoch " << r.epoch + 1 << "/" << epochs << ": loss " << r.loss << " acc " << r.accuracy;
  if (r.validated) line << ", validation loss " << r.validation_loss << " acc " << r.validation_accuracy;
  line << " (" << r.seconds << " s)";
  return line.str();
}

}  // namespace

void apply_recipe(TrainingRunOptions& options) {
  if (options.recipe != "cpu" && options.recipe != "paper") {
    throw UsageError("unknown recipe '" + options.recipe + "' (expected cpu or paper)");
  }
  const Recipe& r = options.recipe == "cpu" ? kCpuRecipe : kPaperRecipe;
  if (options.arch.empty()) {
    options.arch = nn::architecture_name(nn::Architecture::kVgg16);
  } else {
    try {
      nn::parse_architecture(options.arch);
    } catch (const Error& e) {  // an option the caller gave, not a file's content
      throw UsageError(e.what());
    }
  }
  if (options.width == 0) options.width = r.width;
  if (options.epochs == 0) options.epochs = r.epochs;
  if (options.samples_per_class < 0) options.samples_per_class = r.samples_per_class;
  if (options.lr_start == 0) options.lr_start = options.init.empty() ? r.lr_start : kFineTuningLrStart;
  if (options.lr_end == 0) options.lr_end = r.lr_end;
}

nlohmann::json recorded_options(const TrainingRunOptions& o) {
  nlohmann::json record = {{"cache", o.caches},
                           {"recipe", o.recipe},
                           {"arch", o.arch},
                           {"width", o.width},
                           {"epochs", o.epochs},
                           {"samples-per-class", o.samples_per_class},
                           {"lr-start", o.lr_start},
                           {"lr-end", o.lr_end},
                           {"schedule", o.schedule},
                           {"batch", o.batch},
                           {"batch-norm", o.batch_norm},
                           {"dropout", o.dropout},
                           {"validation-fraction", o.validation_fraction},
                           {"validation-offset", o.validation_offset},
                           {"validation-samples", o.validation_samples},
                           {"seed", o.seed},
                           {"mirror", o.mirror}};
  if (!o.init.empty()) record["init"] = o.init;
  return record;
}

nlohmann::json read_recorded_options(const std::string& run) {
  const fs::path path = RunFiles(run).record;
  const nlohmann::json record = read_run_record(path);
  // A run started by an earlier release records only its command line: its
  // options are then the ones given again (the checkpoint refuses any that
  // differ from the run's).
  if (!record.contains("options")) return nlohmann::json::object();
  if (!record.at("options").is_object()) throw InputError(path.string(), "malformed: options is not an object");
  return record.at("options");
}

std::string canonical_command(const TrainingRunOptions& o) {
  // A recorded value as one word of the command line (floats as a stream
  // writes them: 0.1, not the float's 17 digits).
  const auto word = [](const nlohmann::json& v) {
    if (v.is_string()) return shell_word(v.get<std::string>());
    if (!v.is_number_float()) return v.dump();
    std::ostringstream text;
    text << v.get<double>();
    return text.str();
  };
  std::ostringstream c;
  c << "patchseg train --out " << shell_word(o.out);
  const nlohmann::json recorded = recorded_options(o);
  for (const auto& [name, value] : recorded.items())
    for (const nlohmann::json& v : value.is_array() ? value : nlohmann::json::array({value}))
      c << " --" << name << " " << word(v);
  return c.str();
}

std::vector<std::string> held_out_meshes(const std::string& run) {
  const fs::path path = RunFiles(run).record;
  const nlohmann::json record = read_run_record(path);
  std::vector<std::string> held_out;
  try {
    const nlohmann::json& list = record.at("validation_meshes");
    if (!list.is_array()) throw InputError(path.string(), "validation_meshes is not a list of mesh names");
    held_out = list.get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("malformed: ") + json_problem(e));
  }
  if (held_out.empty()) throw InputError(path.string(), "the run held out no validation mesh");
  return held_out;
}

TrainingRunResult run_training(TrainingRunOptions a, const TrainingRunCallbacks& callbacks) {
  // Resuming, the weights come from the run's checkpoint instead.
  std::optional<nn::Checkpoint> initial;
  if (!a.init.empty() && !a.resume) initial = read_initial_model(a);
  apply_recipe(a);
  const RunFiles files(a.out);
  if (a.resume && !fs::exists(files.checkpoint)) {
    throw InputError(files.checkpoint.string(), "nothing to resume: no checkpoint in " + a.out);
  }
  if (!a.resume && fs::exists(files.checkpoint)) {
    throw InputError(files.checkpoint.string(),
                     "a run is already here: pass --resume to continue it or choose another --out");
  }
  if (a.caches.empty()) throw InputError(files.record.string(), "records no cache to resume from: pass --cache");
  std::vector<CacheEntry> train_entries = pooled_training_meshes(a, initial ? &*initial : nullptr, callbacks);
  // By name: copies of a mesh in several caches (say, remeshed) all land on one side.
  std::vector<CacheEntry> validation_entries;
  split_validation(train_entries, a.validation_fraction, a.validation_offset, validation_entries);
  if (train_entries.empty()) throw InputError(a.caches.front(), "every training mesh fell into validation");
  const std::vector<std::string> train_names = names(train_entries);
  const std::vector<std::string> validation_names = names(validation_entries);

  cl::DeviceContext context = cl::DeviceContext::from_options(a.device);
  CacheSampleSource train(context, std::move(train_entries));
  std::unique_ptr<CacheSampleSource> validation;
  // Rank 0 writes the run folder, and so alone needs the validation scores.
  const bool writer = a.communicator == nullptr || a.communicator->rank() == 0;
  if (!validation_entries.empty() && writer) {
    validation = std::make_unique<CacheSampleSource>(context, std::move(validation_entries));
  }

  nn::NetworkOptions model_options = initial ? initial->model : nn::NetworkOptions{};
  model_options.architecture = nn::parse_architecture(a.arch);
  model_options.input_channels = train.sample_shape().c;
  model_options.input_size = train.sample_shape().h;
  model_options.width = a.width;
  model_options.batch_norm = a.batch_norm;
  model_options.dropout = a.dropout;
  model_options.seed = a.seed;
  const std::unique_ptr<nn::Network> network = nn::make_network(context, model_options);
  nn::Network& model = *network;
  if (initial) nn::restore_checkpoint(*initial, a.init, model, nullptr);

  const CacheEntry& first = train.entries().front();
  nn::TrainerOptions t;
  t.epochs = a.epochs;
  t.batch_size = a.batch;
  t.samples_per_class = a.samples_per_class;
  t.schedule = {nn::parse_schedule_kind(a.schedule), a.lr_start, a.lr_end};
  t.seed = a.seed;
  t.mirror_probability = a.mirror;
  t.communicator = a.communicator;
  t.inputs = describe_model_inputs(first.fingerprint, first.channel_names);
  if (writer) {
    t.checkpoint_path = files.checkpoint.string();
    t.log_path = files.log.string();
  }
  t.validation_samples = a.validation_samples;
  t.progress_every = a.progress_every;
  t.on_progress = writer ? callbacks.on_progress : [](const nn::TrainingProgress&) {};
  BestEpoch best = read_best(files.best);
  std::optional<nn::Trainer> trainer;  // made below; on_epoch runs only inside fit()
  if (!text_available() && callbacks.on_message) callbacks.on_message(std::string("curves.png: ") + kMissingFontAdvice);
  t.on_epoch = [&](const nn::EpochRecord& r) {
    write_curves(files);
    // Without validation meshes model.psm follows the latest epoch, the end of the
    // schedule: training accuracy (under dropout, over weights that move during the
    // epoch) would pick an epoch by noise.
    if (!r.validated || r.validation_accuracy > best.accuracy) {
      best = {r.epoch, r.validated ? r.validation_accuracy : -1.0};
      // Weights and state, without the optimizer's velocities (resuming reads checkpoint.psm).
      nn::save_checkpoint(files.model.string(), trainer->model(), nullptr, trainer->state());
      nlohmann::json best_json = {{"epoch", r.epoch}, {"validated", r.validated}};
      if (r.validated) best_json["validation_accuracy"] = r.validation_accuracy;
      write_file_atomically(files.best.string(), [&](std::ostream& o) { o << best_json.dump(2) << "\n"; });
    }
    if (callbacks.on_message) callbacks.on_message(describe_epoch(r, a.epochs));
  };
  if (!writer) t.on_epoch = nullptr;  // rank 0 writes the run folder
  // Made only once the inputs have been read and the device opened; a fresh
  // run that fails before its first checkpoint (a device limit, say) takes
  // its folder away again, so a failed start leaves nothing behind.
  const bool new_folder = writer && !fs::exists(files.folder);
  if (writer) fs::create_directories(files.folder);
  trainer.emplace(model, t);
  if (a.resume) trainer->resume(files.checkpoint.string());

  const nlohmann::json description = {
      {"command", canonical_command(a)},
      {"options", recorded_options(a)},
      {"cache", a.caches.size() == 1 ? nlohmann::json(a.caches.front()) : nlohmann::json(a.caches)},
      {"init", a.init.empty() ? nlohmann::json() : nlohmann::json(a.init)},
      {"recipe", a.recipe},
      {"device", context.info().name},
      {"model", nn::describe(model_options)},
      {"parameters", model.parameter_count()},
      {"epochs", a.epochs},
      {"batch", a.batch},
      {"samples_per_class", a.samples_per_class},
      {"schedule", {{"kind", a.schedule}, {"start", a.lr_start}, {"end", a.lr_end}}},
      {"seed", a.seed},
      {"mirror", a.mirror},
      {"validation_fraction", a.validation_fraction},
      {"validation_offset", a.validation_offset},
      {"validation_samples", a.validation_samples},
      {"train_meshes", train_names},
      {"validation_meshes", validation_names},
      {"train_samples", train.size()},
      {"inputs", nlohmann::json::parse(t.inputs)}};
  if (writer) write_file_atomically(files.record.string(), [&](std::ostream& o) { o << description.dump(2) << "\n"; });
  if (writer && callbacks.on_message) {
    std::ostringstream line;
    line << nn::describe(model_options) << ", " << model.parameter_count() << " parameters, " << train_names.size()
         << " training meshes (" << train.size() << " samples), " << validation_names.size()
         << " validation meshes, on " << context.info().name << ranks_text(a.communicator) << "; starting at epoch "
         << trainer->state().epoch + 1 << "/" << a.epochs;
    callbacks.on_message(line.str());
  }
  try {
    trainer->fit(train, validation.get());
  } catch (...) {
    std::error_code ignored;
    if (new_folder && !fs::exists(files.checkpoint)) fs::remove_all(files.folder, ignored);
    throw;
  }
  TrainingRunResult result;
  result.epochs = a.epochs;
  result.validated = !validation_names.empty();
  result.writer = writer;
  result.best_epoch = best.epoch;
  result.best_accuracy = best.accuracy;
  result.model_path = files.model.string();
  return result;
}

}  // namespace patchseg::pipeline
