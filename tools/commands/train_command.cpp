// patchseg train --cache CACHE [--cache CACHE2 ...] --out RUN: trains the
// VGG16 classifier on the preprocessed training meshes (grids rasterized on the device per batch),
// validating on a held-out part of them; with --init MODEL it starts from a
// trained model's weights (fine-tuning) instead of a random initialization. RUN receives
//   checkpoint.psm  the latest epoch (atomic; --resume continues from it)
//   model.psm       the epoch with the best validation accuracy, the latest without
//                   validation meshes (the model to use)
//   log.csv         one line per epoch;  curves.png  loss and accuracy curves
//   run.json        the options and the meshes of each split

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>

#include "host/cl/device_context.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "pipeline/preprocess_cache.hpp"
#include "host/render/curve_plot.hpp"
#include "host/render/png_writer.hpp"
#include "pipeline/cache_sample_source.hpp"
#include "nn/checkpoint.hpp"
#include "pipeline/model_inputs.hpp"
#include "nn/trainer.hpp"
#include "tools/commands/commands.hpp"

namespace patchseg::tools {
namespace {

namespace fs = std::filesystem;

// A recipe's defaults; options given on the command line override them.
struct Recipe {
  double width;
  int epochs;
  int samples_per_class;
  double lr_start, lr_end;
};

// cpu: a quarter-width network for a few epochs, about 40 minutes on two cores;
// paper: full width, 200 epochs of 5000 samples per label, 1e-3 -> 1e-9.
const Recipe kCpuRecipe{0.25, 40, 4000, 1e-2, 1e-5};
const Recipe kPaperRecipe{1.0, 200, 5000, 1e-3, 1e-9};

struct TrainArgs {
  std::vector<std::string> caches;  // their training splits are pooled
  std::string out, init, recipe = "cpu", device, schedule = "exponential";
  double width = 0, lr_start = 0, lr_end = 0, validation_fraction = 0.1, mirror = 0;
  int epochs = 0, samples_per_class = -1, batch = 64;
  std::size_t validation_samples = 4000, progress_every = 50;
  bool batch_norm = true, resume = false;
  float dropout = 0.5f;
  std::uint64_t seed = 1;
};

void apply_recipe(TrainArgs& a) {
  if (a.recipe != "cpu" && a.recipe != "paper") throw Error("unknown recipe " + a.recipe);
  const Recipe& r = a.recipe == "cpu" ? kCpuRecipe : kPaperRecipe;
  if (a.width == 0) a.width = r.width;
  if (a.epochs == 0) a.epochs = r.epochs;
  if (a.samples_per_class < 0) a.samples_per_class = r.samples_per_class;
  if (a.lr_start == 0) a.lr_start = r.lr_start;
  if (a.lr_end == 0) a.lr_end = r.lr_end;
}

// The columns of the trainer's CSV log, for the plot.
struct LogColumns {
  std::vector<double> loss, accuracy, validation_loss, validation_accuracy;
};

LogColumns read_log(const std::string& path) {
  LogColumns c;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) {
      v.push_back(cell.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(cell));
    }
    if (v.size() < 8) continue;
    c.loss.push_back(v[3]);
    c.accuracy.push_back(v[4]);
    c.validation_loss.push_back(v[6]);
    c.validation_accuracy.push_back(v[7]);
  }
  return c;
}

void write_curves(const std::string& log_path, const std::string& png_path) {
  const LogColumns c = read_log(log_path);
  const Rgb train{31, 119, 180}, validation{214, 39, 40};
  const std::vector<CurvePanel> panels = {
      {{{c.loss, train}, {c.validation_loss, validation}}, false},
      {{{c.accuracy, train}, {c.validation_accuracy, validation}}, true}};
  write_png(plot_curves(panels), png_path);
}

// `word` as one POSIX shell word: single-quoted unless it is plain.
std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || std::string_view("_./:=+-,@%").find(ch) != std::string_view::npos;
  });
  if (plain) return word;
  std::string quoted = "'";
  for (const char ch : word) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return quoted + "'";
}

// The words of a command line written by canonical_command (plain words,
// single-quoted pieces and backslash-escaped characters; adjacent pieces
// join into one word).
std::vector<std::string> shell_words(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false, quoted = false, escaped = false;
  for (const char ch : line) {
    if (escaped) {
      word += ch;
      escaped = false;
    } else if (quoted) {
      if (ch == '\'') quoted = false;
      else word += ch;
    } else if (ch == '\\') {
      escaped = in_word = true;
    } else if (ch == '\'') {
      quoted = in_word = true;
    } else if (ch == ' ') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += ch;
      in_word = true;
    }
  }
  if (quoted || escaped) throw Error("unterminated quote in the recorded command: " + line);
  if (in_word) words.push_back(word);
  return words;
}

// Every option spelled out: the command that repeats this run exactly.
std::string canonical_command(const TrainArgs& a) {
  std::ostringstream c;
  c << "patchseg train";
  for (const std::string& cache : a.caches) c << " --cache " << shell_word(cache);
  c << " --out " << shell_word(a.out);
  if (!a.init.empty()) c << " --init " << shell_word(a.init);
  c << " --recipe " << a.recipe
    << " --width " << a.width << " --epochs " << a.epochs << " --samples-per-class "
    << a.samples_per_class << " --lr-start " << a.lr_start << " --lr-end " << a.lr_end
    << " --schedule " << a.schedule << " --batch " << a.batch << " --batch-norm "
    << (a.batch_norm ? "true" : "false") << " --dropout " << a.dropout << " --validation-fraction "
    << a.validation_fraction << " --validation-samples " << a.validation_samples << " --seed "
    << a.seed << " --mirror " << a.mirror;
  return c.str();
}

std::string inputs_description(const pipeline::CacheSampleSource& source) {
  const pipeline::CacheEntry& e = source.entries().front();
  return pipeline::describe_model_inputs(e.fingerprint, e.channel_names);
}

std::vector<std::string> names(const std::vector<pipeline::CacheEntry>& entries) {
  std::vector<std::string> n;
  for (const pipeline::CacheEntry& e : entries) n.push_back(e.name);
  return n;
}

// Best validation accuracy so far, kept beside model.psm across resumes.
struct Best {
  int epoch = -1;
  double accuracy = -1.0;
};

Best read_best(const fs::path& path) {
  Best b;
  std::ifstream in(path);
  if (!in) return b;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    b.epoch = j.at("epoch").get<int>();
    if (j.contains("validation_accuracy")) b.accuracy = j.at("validation_accuracy").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("malformed: ") + e.what());
  }
  return b;
}

// --init MODEL: the checkpoint to start from. Its architecture is the run's
// (a --width given must agree), and run_train checks that the caches hold
// the inputs it was trained on.
nn::Checkpoint read_initial_model(TrainArgs& a) {
  nn::Checkpoint initial = nn::read_checkpoint(a.init);
  if (a.width != 0 && a.width != initial.model.width) {
    std::ostringstream message;
    message << "the model has width " << initial.model.width << ", --width " << a.width << " was given";
    throw InputError(a.init, message.str());
  }
  a.width = initial.model.width;
  a.batch_norm = initial.model.batch_norm;
  return initial;
}

void run_train(TrainArgs& a, const RuntimeSettings& settings) {
  // Resuming, the weights come from the run's checkpoint instead.
  std::optional<nn::Checkpoint> initial;
  if (!a.init.empty() && !a.resume) initial = read_initial_model(a);
  apply_recipe(a);
  const fs::path run(a.out);
  const fs::path checkpoint = run / "checkpoint.psm", model_path = run / "model.psm";
  const fs::path log = run / "log.csv", best_path = run / "best.json";
  if (a.resume && !fs::exists(checkpoint)) {
    throw InputError(checkpoint.string(), "nothing to resume: no checkpoint in " + a.out);
  }
  if (!a.resume && fs::exists(checkpoint)) {
    throw InputError(checkpoint.string(),
                     "a run is already here: pass --resume to continue it or choose another --out");
  }
  if (a.caches.empty()) {
    throw InputError((run / "run.json").string(), "records no cache to resume from: pass --cache");
  }
  std::vector<pipeline::CacheEntry> train_entries;
  for (const std::string& cache : a.caches) {
    std::cerr << "patchseg train: reading " << cache << "/train\n";
    std::vector<pipeline::CacheEntry> entries = pipeline::read_cache_split(cache, "train");
    if (!train_entries.empty() && entries.front().fingerprint != train_entries.front().fingerprint) {
      throw InputError(cache, "made with other preprocess options than " + a.caches.front() +
                                  " (preprocess every cache with the same options)");
    }
    std::move(entries.begin(), entries.end(), std::back_inserter(train_entries));
  }
  if (initial && pipeline::preprocess_fingerprint(pipeline::model_inputs(*initial, a.init).options) !=
                     train_entries.front().fingerprint) {
    throw InputError(a.caches.front(), "made with other preprocess options than " + a.init +
                                           " was trained on (make the cache with preprocess --like " + a.init + ")");
  }
  // By name: copies of a mesh in several caches (say, remeshed) all land on one side.
  std::vector<pipeline::CacheEntry> validation_entries;
  pipeline::split_validation(train_entries, a.validation_fraction, validation_entries);
  if (train_entries.empty()) throw InputError(a.caches.front(), "every training mesh fell into validation");
  const std::vector<std::string> train_names = names(train_entries);
  const std::vector<std::string> validation_names = names(validation_entries);

  cl::DeviceContext context = cl::DeviceContext::from_options(settings.device_options(a.device));
  pipeline::CacheSampleSource train(context, std::move(train_entries));
  std::unique_ptr<pipeline::CacheSampleSource> validation;
  if (!validation_entries.empty()) {
    validation = std::make_unique<pipeline::CacheSampleSource>(context, std::move(validation_entries));
  }

  nn::Vgg16Options model_options = initial ? initial->model : nn::Vgg16Options{};
  model_options.input_channels = train.sample_shape().c;
  model_options.input_size = train.sample_shape().h;
  model_options.width = a.width;
  model_options.batch_norm = a.batch_norm;
  model_options.dropout = a.dropout;
  model_options.seed = a.seed;
  nn::Vgg16 model(context, model_options);
  if (initial) nn::restore_checkpoint(*initial, a.init, model, nullptr);

  nn::TrainerOptions t;
  t.epochs = a.epochs;
  t.batch_size = a.batch;
  t.samples_per_class = a.samples_per_class;
  t.schedule = {nn::parse_schedule_kind(a.schedule), a.lr_start, a.lr_end};
  t.seed = a.seed;
  t.mirror_probability = a.mirror;
  t.inputs = inputs_description(train);
  t.checkpoint_path = checkpoint.string();
  t.log_path = log.string();
  t.validation_samples = a.validation_samples;
  t.progress_every = a.progress_every;
  Best best = read_best(best_path);
  std::optional<nn::Trainer> trainer;  // made below; on_epoch runs only inside fit()
  t.on_epoch = [&](const nn::EpochRecord& r) {
    write_curves(log.string(), (run / "curves.png").string());
    // Without validation meshes model.psm follows the latest epoch, the end of the
    // schedule: training accuracy (under dropout, over weights that move during the
    // epoch) would pick an epoch by noise.
    if (!r.validated || r.validation_accuracy > best.accuracy) {
      best = {r.epoch, r.validated ? r.validation_accuracy : -1.0};
      // Weights and state, without the optimizer's velocities (resuming reads checkpoint.psm).
      nn::save_checkpoint(model_path.string(), trainer->model(), nullptr, trainer->state());
      nlohmann::json best_json = {{"epoch", r.epoch}, {"validated", r.validated}};
      if (r.validated) best_json["validation_accuracy"] = r.validation_accuracy;
      write_file_atomically(best_path.string(), [&](std::ostream& o) { o << best_json.dump(2) << "\n"; });
    }
    std::cerr << "epoch " << r.epoch + 1 << "/" << a.epochs << ": loss " << r.loss << " acc "
              << r.accuracy;
    if (r.validated) std::cerr << ", validation loss " << r.validation_loss << " acc " << r.validation_accuracy;
    std::cerr << " (" << r.seconds << " s)\n";
  };
  // Made only once the inputs have been read and the device opened; a fresh
  // run that fails before its first checkpoint (a device limit, say) takes
  // its folder away again, so a failed start leaves nothing behind.
  const bool new_folder = !fs::exists(run);
  fs::create_directories(run);
  trainer.emplace(model, t);
  if (a.resume) trainer->resume(checkpoint.string());

  const nlohmann::json description = {
      {"command", canonical_command(a)},
      {"cache", a.caches.size() == 1 ? nlohmann::json(a.caches.front()) : nlohmann::json(a.caches)},
      {"init", a.init.empty() ? nlohmann::json() : nlohmann::json(a.init)},
      {"recipe", a.recipe}, {"device", context.info().name},
      {"model", nn::describe(model_options)}, {"parameters", model.parameter_count()},
      {"epochs", a.epochs}, {"batch", a.batch}, {"samples_per_class", a.samples_per_class},
      {"schedule", {{"kind", a.schedule}, {"start", a.lr_start}, {"end", a.lr_end}}},
      {"seed", a.seed}, {"mirror", a.mirror}, {"validation_fraction", a.validation_fraction},
      {"validation_samples", a.validation_samples}, {"train_meshes", train_names},
      {"validation_meshes", validation_names}, {"train_samples", train.size()},
      {"inputs", nlohmann::json::parse(t.inputs)}};
  write_file_atomically((run / "run.json").string(),
                        [&](std::ostream& o) { o << description.dump(2) << "\n"; });
  std::cerr << "patchseg train: " << nn::describe(model_options) << ", " << model.parameter_count()
            << " parameters, " << train_names.size() << " training meshes (" << train.size()
            << " samples), " << validation_names.size() << " validation meshes, on "
            << context.info().name << "; starting at epoch " << trainer->state().epoch + 1 << "/"
            << a.epochs << "\n";
  try {
    trainer->fit(train, validation.get());
  } catch (...) {
    std::error_code ignored;
    if (new_folder && !fs::exists(checkpoint)) fs::remove_all(run, ignored);
    throw;
  }
  std::cout << "trained " << a.epochs << " epochs; ";
  if (validation_names.empty())
    std::cout << "no validation meshes, so the model is the latest epoch";
  else
    std::cout << "best validation accuracy " << best.accuracy << " at epoch " << best.epoch + 1;
  std::cout << "; model " << model_path.string() << "\n";
}

// --resume: the options not given on the command line are the run's own,
// from the command its run.json records, so `train --out RUN --resume`
// continues RUN as it was started.
void take_recorded_options(CLI::App& command, const std::string& out) {
  const fs::path path = fs::path(out) / "run.json";
  std::ifstream in(path);
  if (!in) return;  // the trainer then names what is missing
  std::vector<std::string> words;
  try {
    words = shell_words(nlohmann::json::parse(in).at("command").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("malformed: ") + e.what());
  } catch (const Error& e) {
    throw InputError(path.string(), e.what());
  }
  std::map<std::string, std::vector<std::string>> recorded;
  for (std::size_t i = 0; i + 1 < words.size(); ++i) {
    if (words[i].rfind("--", 0) == 0) {
      recorded[words[i]].push_back(words[i + 1]);
      ++i;  // the value
    }
  }
  for (const auto& [name, values] : recorded) {
    CLI::Option* option = command.get_option_no_throw(name);
    if (option == nullptr || option->count() > 0) continue;
    option->add_result(values);
    try {
      option->run_callback();
    } catch (const CLI::Error& e) {
      throw InputError(path.string(), "recorded " + name + ": " + e.what());
    }
  }
}

}  // namespace

void add_train_command(CLI::App& app, const RuntimeSettings& settings) {
  auto* cmd = app.add_subcommand("train", "Train the classifier on a preprocess cache");
  auto a = std::make_shared<TrainArgs>();
  cmd->add_option("--cache", a->caches,
                  "Preprocess cache (patchseg preprocess --out); repeated, the caches' training meshes are pooled "
                  "(same preprocess options; a mesh name in several caches goes to one side of the validation split); "
                  "with --resume, the run's own if not given")
      ->allow_extra_args(false);
  cmd->add_option("--out", a->out, "Run folder: checkpoint.psm, model.psm, log.csv, curves.png")->required();
  cmd->add_option("--init", a->init,
                  "Start from this trained model's weights (fine-tuning; its width, and caches made with its "
                  "preprocess options: preprocess --like MODEL) instead of a random initialization; the "
                  "optimizer, learning-rate curve and epochs start afresh");
  cmd->add_option("--recipe", a->recipe,
                  "Defaults: cpu (width 0.25, 40 epochs, 4000 samples/label, lr 1e-2 -> 1e-5) or "
                  "paper (width 1, 200 epochs, 5000 samples/label, lr 1e-3 -> 1e-9)")
      ->check(CLI::IsMember({"cpu", "paper"}))
      ->capture_default_str();
  cmd->add_option("--width", a->width, "Channel width multiplier (recipe's if not given)");
  cmd->add_option("--epochs", a->epochs, "Epochs (recipe's if not given)")->check(CLI::PositiveNumber);
  cmd->add_option("--samples-per-class", a->samples_per_class,
                  "Samples drawn per label each epoch, 0 = every sample (recipe's if not given)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--lr-start", a->lr_start, "First learning rate (recipe's if not given)");
  cmd->add_option("--lr-end", a->lr_end, "Last learning rate (recipe's if not given)");
  cmd->add_option("--schedule", a->schedule, "Learning-rate curve: exponential, linear, constant")
      ->check(CLI::IsMember({"exponential", "linear", "constant"}))
      ->capture_default_str();
  cmd->add_option("--batch", a->batch, "Mini-batch size")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--batch-norm", a->batch_norm, "Batch normalization after each convolution")
      ->capture_default_str();
  cmd->add_option("--dropout", a->dropout, "Dropout after fc6 and fc7")->capture_default_str();
  cmd->add_option("--validation-fraction", a->validation_fraction,
                  "Share of the training meshes held out for validation (by name hash)")
      ->capture_default_str();
  cmd->add_option("--validation-samples", a->validation_samples,
                  "Validation samples scored each epoch (fixed subset), 0 = all")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Initialization and sampling seed")->capture_default_str();
  cmd->add_option("--mirror", a->mirror,
                  "Share of the training samples mirrored across the flow direction each epoch "
                  "(left and right limbs are mirror images)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--device", a->device, "OpenCL device: index or name substring");
  cmd->add_option("--progress-every", a->progress_every, "Batches between progress lines")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--resume", a->resume,
                "Continue the run in --out from its checkpoint, with the options it was started with "
                "(those given here must agree with them)");
  cmd->callback([cmd, a, &settings] {
    if (a->resume) take_recorded_options(*cmd, a->out);
    if (a->caches.empty() && !a->resume) throw CLI::RequiredError("--cache");
    run_train(*a, settings);
  });
}

}  // namespace patchseg::tools
