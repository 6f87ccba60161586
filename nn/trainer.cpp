#include "nn/trainer.hpp"

#include <algorithm>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

namespace {

// The columns of the CSV log, in the order write_log writes them.
constexpr const char* kLogHeader =
    "epoch,learning_rate,samples,loss,accuracy,seconds,validation_loss,validation_accuracy";

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60)
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

}  // namespace

std::string format_progress(const TrainingProgress& p) {
  char text[256];
  std::snprintf(text, sizeof text, "epoch %d/%d batch %zu/%zu lr %.2e loss %.4f acc %.3f %.1f samples/s ETA %s",
                p.epoch + 1, p.epochs, p.batch, p.batches, p.learning_rate, p.loss, p.accuracy, p.samples_per_second,
                format_duration(p.eta_seconds).c_str());
  return text;
}

Trainer::Trainer(Network& model, TrainerOptions options)
    : model_(&model),
      options_(std::move(options)),
      sgd_(model.context(),
           SgdOptions{static_cast<float>(options_.schedule.start), options_.momentum, options_.weight_decay}),
      loss_(model.context()),
      rng_(options_.seed) {
  if (options_.epochs <= 0) throw Error("training: epochs must be positive");
  if (options_.batch_size <= 0) throw Error("training: batch_size must be positive");
  if (options_.samples_per_class < 0) throw Error("training: samples_per_class must be >= 0");
  if (options_.progress_every == 0) throw Error("training: progress_every must be positive");
  if (!(options_.mirror_probability >= 0.0 && options_.mirror_probability <= 1.0)) {
    throw Error("training: mirror_probability must be in [0, 1], got " + std::to_string(options_.mirror_probability));
  }
  if (options_.mirror_probability > 0.0) mirror_.emplace(model.context());
  options_.schedule.rate(0, options_.epochs);  // validates the schedule
  if (!options_.on_progress) {
    options_.on_progress = [](const TrainingProgress& p) { std::cerr << format_progress(p) << "\n"; };
  }
  state_.epochs = options_.epochs;
  state_.schedule = options_.schedule;
  state_.sgd = sgd_.options();
  state_.batch_size = options_.batch_size;
  state_.samples_per_class = options_.samples_per_class;
  state_.seed = options_.seed;
  state_.mirror_probability = options_.mirror_probability;
  state_.inputs = options_.inputs;
  std::ostringstream rng_text;
  rng_text << rng_;
  state_.sampler_rng = rng_text.str();
  if (options_.communicator != nullptr && options_.communicator->size() > 1) start_data_parallel();
}

void Trainer::start_data_parallel() {
  Communicator& c = *options_.communicator;
  ranks_ = c.size();
  rank_ = c.rank();
  if (options_.batch_size < ranks_) {
    throw Error("training: batch " + std::to_string(options_.batch_size) + " cannot be split over " +
                std::to_string(ranks_) + " ranks (the batch is the global one: at least one sample per rank)");
  }
  // Rank 0's weights (a model given with --init is read by every rank, but
  // one copy rules out any difference).
  for (const Network::NamedTensor& t : model_->state_tensors()) {
    std::vector<float> values = t.tensor->download();
    c.broadcast(values, 0);
    t.tensor->upload(values);
  }
  model_->set_communicator(&c);
  // Every layer's parameters but those the synchronised batch norms have summed already.
  std::vector<std::vector<Parameter*>> summed;
  for (const Network::NamedLayer& l : model_->layers()) {
    auto* bn = dynamic_cast<BatchNorm2d*>(l.layer);
    summed.push_back(bn != nullptr && bn->synchronised() ? std::vector<Parameter*>{} : l.layer->parameters());
  }
  buckets_.emplace(c, std::move(summed), options_.bucket_bytes);
}

void Trainer::resume(const std::string& path) {
  const Checkpoint c = read_checkpoint(path);
  const TrainingState& t = c.training;
  std::vector<std::string> diff;
  auto differ = [&diff](const std::string& field, const auto& in_file, const auto& in_options) {
    if (in_file == in_options) return;
    std::ostringstream s;
    s << field << " " << in_file << " in the checkpoint, " << in_options << " in the options";
    diff.push_back(s.str());
  };
  // The model seed also seeds the dropout masks.
  differ("model seed", c.model.seed, model_->options().seed);
  differ("batch_size", t.batch_size, options_.batch_size);
  differ("samples_per_class", t.samples_per_class, options_.samples_per_class);
  differ("seed", t.seed, options_.seed);
  differ("mirror_probability", t.mirror_probability, options_.mirror_probability);
  differ("schedule", schedule_kind_name(t.schedule.kind), schedule_kind_name(options_.schedule.kind));
  differ("schedule start", t.schedule.start, options_.schedule.start);
  differ("schedule end", t.schedule.end, options_.schedule.end);
  differ("momentum", t.sgd.momentum, options_.momentum);
  differ("weight_decay", t.sgd.weight_decay, options_.weight_decay);
  differ("inputs", t.inputs, options_.inputs);
  if (!diff.empty()) {
    std::string message = "cannot resume: the training options differ: ";
    for (std::size_t i = 0; i < diff.size(); ++i) message += (i ? "; " : "") + diff[i];
    throw InputError(path, message);
  }
  std::istringstream rng_text(t.sampler_rng);
  std::mt19937_64 rng;
  if (!(rng_text >> rng)) throw InputError(path, "malformed sampler_rng state");
  restore_checkpoint(c, path, *model_, &sgd_);
  rng_ = rng;
  state_ = t;
  state_.epochs = options_.epochs;
  truncate_log();
}

void Trainer::truncate_log() const {
  if (options_.log_path.empty() || !std::filesystem::exists(options_.log_path)) return;
  std::ifstream in(options_.log_path);
  std::vector<std::string> lines;
  for (std::string line; lines.size() < static_cast<std::size_t>(state_.epoch) + 1 && std::getline(in, line);)
    lines.push_back(line);
  write_file_atomically(options_.log_path, [&](std::ostream& out) {
    for (const std::string& line : lines) out << line << "\n";
  });
}

std::uint64_t Trainer::bounded(std::uint64_t n) {
  // Rejection sampling: accept draws below the largest multiple of n.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t x;
  do x = rng_();
  while (x >= limit);
  return x % n;
}

template <typename T>
void Trainer::shuffle(std::vector<T>& v) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[bounded(i)]);
}

std::vector<std::size_t> Trainer::draw_epoch(const SampleSource& train) {
  std::vector<std::vector<std::size_t>> by_class;
  for (std::size_t id = 0; id < train.size(); ++id) {
    const int label = train.label(id);
    if (label < 0) continue;
    if (static_cast<std::size_t>(label) >= by_class.size()) by_class.resize(label + 1);
    by_class[label].push_back(id);
  }
  std::vector<std::size_t> ids;
  if (options_.samples_per_class == 0) {
    for (const auto& c : by_class) ids.insert(ids.end(), c.begin(), c.end());
  } else {
    const auto k = static_cast<std::size_t>(options_.samples_per_class);
    for (auto& c : by_class) {
      if (c.empty()) continue;
      std::size_t drawn = 0;
      while (drawn < k) {
        shuffle(c);
        const std::size_t take = std::min(k - drawn, c.size());
        ids.insert(ids.end(), c.begin(), c.begin() + static_cast<std::ptrdiff_t>(take));
        drawn += take;
      }
    }
  }
  shuffle(ids);
  return ids;
}

std::vector<std::int32_t> Trainer::draw_mirrors(std::size_t count) {
  std::vector<std::int32_t> flags(count, 0);
  if (options_.mirror_probability == 0.0) return flags;
  constexpr std::uint64_t kSteps = std::uint64_t{1} << 32;
  const auto threshold = static_cast<std::uint64_t>(options_.mirror_probability * static_cast<double>(kSteps));
  for (std::int32_t& f : flags) f = bounded(kSteps) < threshold;
  return flags;
}

EpochRecord Trainer::train_epoch(SampleSource& train, SampleSource* validation) {
  if (state_.epoch >= options_.epochs) {
    throw Error("training: all " + std::to_string(options_.epochs) + " epochs are done");
  }
  const Shape expected = model_->input_shape(1);
  if (!(train.sample_shape() == expected)) {
    throw Error("training: samples are " + train.sample_shape().str() + ", the model takes " + expected.str());
  }
  const int epoch = state_.epoch;
  EpochRecord record;
  record.epoch = epoch;
  record.learning_rate = options_.schedule.rate(epoch, options_.epochs);
  sgd_.set_learning_rate(static_cast<float>(record.learning_rate));

  const std::vector<std::size_t> ids = draw_epoch(train);
  if (ids.empty()) throw Error("training: the training source has no labelled samples");
  const std::vector<std::int32_t> mirrors = draw_mirrors(ids.size());
  const auto batch_size = static_cast<std::size_t>(options_.batch_size);
  const auto ranks = static_cast<std::size_t>(ranks_), rank = static_cast<std::size_t>(rank_);
  // A last batch of fewer samples than ranks is left out (data-parallel only).
  std::size_t batches = (ids.size() + batch_size - 1) / batch_size;
  if (ids.size() % batch_size != 0 && ids.size() % batch_size < ranks) --batches;
  if (batches == 0) throw Error("training: fewer labelled samples than ranks");
  const int classes = model_->options().classes;

  model_->set_mode(Mode::kTrain);
  const std::vector<Parameter*> parameters = model_->parameters();
  const Clock::time_point t0 = Clock::now();
  // This rank's loss and hits over `done_here` samples; `done` counts every rank's.
  double loss_sum = 0.0;
  std::size_t correct = 0, done = 0, done_here = 0;
  std::vector<std::size_t> part;
  std::vector<std::int32_t> part_mirrors;
  std::vector<int> rank_samples(ranks);
  auto report = [&](std::size_t batch) {
    TrainingProgress p;
    p.epoch = epoch;
    p.epochs = options_.epochs;
    p.batch = batch;
    p.batches = batches;
    p.learning_rate = record.learning_rate;
    p.loss = done_here ? loss_sum / static_cast<double>(done_here) : 0.0;
    p.accuracy = done_here ? static_cast<double>(correct) / static_cast<double>(done_here) : 0.0;
    const double elapsed = seconds_since(t0);
    p.samples_per_second = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double remaining =
        static_cast<double>(ids.size() - done) + static_cast<double>(ids.size()) * (options_.epochs - epoch - 1);
    p.eta_seconds =
        p.samples_per_second > 0 ? remaining / p.samples_per_second : std::numeric_limits<double>::infinity();
    options_.on_progress(p);
  };

  for (std::size_t b = 0; b < batches; ++b) {
    const std::size_t batch_first = b * batch_size;
    const std::size_t whole = std::min(ids.size(), batch_first + batch_size) - batch_first;
    // This rank's part of the batch.
    const std::size_t first = batch_first + whole * rank / ranks;
    const std::size_t last = batch_first + whole * (rank + 1) / ranks;
    part.assign(ids.begin() + static_cast<std::ptrdiff_t>(first), ids.begin() + static_cast<std::ptrdiff_t>(last));
    train.batch(model_->context(), part, inputs_, labels_);
    model_->set_first_sample(first - batch_first);
    if (buckets_) {
      for (std::size_t r = 0; r < ranks; ++r)
        rank_samples[r] = static_cast<int>(whole * (r + 1) / ranks - whole * r / ranks);
      model_->set_rank_samples(rank_samples);
    }
    if (mirror_) {
      part_mirrors.assign(mirrors.begin() + static_cast<std::ptrdiff_t>(first),
                          mirrors.begin() + static_cast<std::ptrdiff_t>(last));
      mirror_->mirror(inputs_, part_mirrors);
    }
    const Tensor& logits = model_->forward(inputs_);
    const float loss = loss_.forward(logits, labels_);
    const std::vector<int> best = argmax_rows(logits.download(), classes);
    if (buckets_) {
      model_->backward(loss_.backward(static_cast<int>(whole)),
                       [&](std::size_t layer) { buckets_->layer_done(layer); });
      buckets_->finish();
    } else {
      model_->backward(loss_.backward());
    }
    sgd_.step(parameters);
    loss_sum += static_cast<double>(loss) * static_cast<double>(part.size());
    for (std::size_t i = 0; i < part.size(); ++i) correct += best[i] == labels_[i];
    done += whole;
    done_here += part.size();
    ++state_.optimizer_steps;
    if ((b + 1) % options_.progress_every == 0 || b + 1 == batches) report(b + 1);
  }
  model_->context().finish();
  if (ranks_ > 1) {
    std::vector<double> totals{loss_sum, static_cast<double>(correct)};
    options_.communicator->sum(totals);
    loss_sum = totals[0];
    correct = static_cast<std::size_t>(totals[1]);
  }
  record.samples = done;
  record.loss = loss_sum / static_cast<double>(done);
  record.accuracy = static_cast<double>(correct) / static_cast<double>(done);
  record.seconds = seconds_since(t0);
  if (validation != nullptr) {
    if (validation_ids_.empty()) {
      for (std::size_t id = 0; id < validation->size(); ++id)
        if (validation->label(id) >= 0) validation_ids_.push_back(id);
      if (options_.validation_samples > 0 && options_.validation_samples < validation_ids_.size()) {
        // A partial Fisher-Yates on its own engine: the sampler's stream is untouched.
        std::mt19937_64 pick(options_.seed ^ 0x5bd1e9955bd1e995ull);
        for (std::size_t i = 0; i < options_.validation_samples; ++i) {
          const std::size_t j = i + pick() % (validation_ids_.size() - i);
          std::swap(validation_ids_[i], validation_ids_[j]);
        }
        validation_ids_.resize(options_.validation_samples);
        std::sort(validation_ids_.begin(), validation_ids_.end());
      }
    }
    const Evaluation e = evaluate(*model_, *validation, validation_ids_, options_.validation_chunk);
    record.validated = true;
    record.validation_loss = e.loss;
    record.validation_accuracy = e.accuracy;
  }

  state_.epoch = epoch + 1;
  state_.samples_seen += done;
  state_.last_loss = record.loss;
  state_.last_accuracy = record.accuracy;
  std::ostringstream rng_text;
  rng_text << rng_;
  state_.sampler_rng = rng_text.str();
  // The checkpoint goes last: whatever the log and on_epoch wrote for this
  // epoch is redone, identically, by a run resumed after a kill before it.
  write_log(record);
  if (options_.on_epoch) options_.on_epoch(record);
  if (!options_.checkpoint_path.empty()) {
    save_checkpoint(options_.checkpoint_path, *model_, &sgd_, state_);
  }
  return record;
}

std::vector<EpochRecord> Trainer::fit(SampleSource& train, SampleSource* validation) {
  std::vector<EpochRecord> records;
  while (state_.epoch < options_.epochs) records.push_back(train_epoch(train, validation));
  return records;
}

void Trainer::write_log(const EpochRecord& r) {
  if (options_.log_path.empty()) return;
  const bool fresh = r.epoch == 0;
  std::ofstream out(options_.log_path, fresh ? std::ios::trunc : std::ios::app);
  if (!out) throw InputError(options_.log_path, "cannot open the training log");
  if (fresh) out << kLogHeader << "\n";
  char line[256];
  if (r.validated) {
    std::snprintf(line, sizeof line, "%d,%.9g,%zu,%.9g,%.9g,%.3f,%.9g,%.9g\n", r.epoch, r.learning_rate, r.samples,
                  r.loss, r.accuracy, r.seconds, r.validation_loss, r.validation_accuracy);
  } else {
    std::snprintf(line, sizeof line, "%d,%.9g,%zu,%.9g,%.9g,%.3f,,\n", r.epoch, r.learning_rate, r.samples, r.loss,
                  r.accuracy, r.seconds);
  }
  out << line;
  if (!out) throw InputError(options_.log_path, "writing the training log failed");
}

std::vector<EpochRecord> read_training_log(const std::string& path) {
  std::vector<EpochRecord> records;
  std::ifstream in(path);
  if (!in) return records;
  const auto cells = [](const std::string& line) {
    std::vector<std::string> row;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) row.push_back(cell);
    if (!line.empty() && line.back() == ',') row.emplace_back();
    return row;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = cells(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(path, "the training log has no column " + name);
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t epoch = column("epoch"), rate = column("learning_rate"), samples = column("samples"),
                    loss = column("loss"), accuracy = column("accuracy"), seconds = column("seconds"),
                    validation_loss = column("validation_loss"), validation_accuracy = column("validation_accuracy");
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    const std::vector<std::string> row = cells(line);
    if (row.size() != header.size()) {
      throw InputError(path, "line " + std::to_string(line_number) + " has " + std::to_string(row.size()) +
                                 " cells, the header " + std::to_string(header.size()));
    }
    try {
      EpochRecord r;
      r.epoch = std::stoi(row[epoch]);
      r.learning_rate = std::stod(row[rate]);
      r.samples = std::stoull(row[samples]);
      r.loss = std::stod(row[loss]);
      r.accuracy = std::stod(row[accuracy]);
      r.seconds = std::stod(row[seconds]);
      r.validated = !row[validation_accuracy].empty();
      if (r.validated) {
        r.validation_loss = std::stod(row[validation_loss]);
        r.validation_accuracy = std::stod(row[validation_accuracy]);
      }
      records.push_back(r);
    } catch (const std::logic_error&) {
      throw InputError(path, "line " + std::to_string(line_number) + " holds a cell that is not a number");
    }
  }
  return records;
}

}  // namespace patchseg::nn
