// The trainer: class-balanced epoch draws, learning on a separable data set,
// bit-identical resume, the CSV log and progress reports, option checks.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "host/core/error.hpp"
#include "nn/trainer.hpp"
#include "tests/nn/nn_test_support.hpp"
#include "tests/nn/training_test_support.hpp"
#include "tests/support/temp_path.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;
namespace fs = std::filesystem;

namespace {

fs::path trainer_temp_path(const std::string& name) {
  return patchseg::testing::temp_path("patchseg_trainer_test", name);
}

TrainerOptions quiet(TrainerOptions o) {
  o.on_progress = [](const TrainingProgress&) {};
  return o;
}

// An unbalanced labelled source: class 0 has 3 samples, class 1 has 50,
// class 2 none, class 3 has 10, plus 4 unlabelled samples.
MemorySampleSource unbalanced_source() {
  std::vector<int> labels;
  for (int i = 0; i < 3; ++i) labels.push_back(0);
  for (int i = 0; i < 50; ++i) labels.push_back(1);
  for (int i = 0; i < 10; ++i) labels.push_back(3);
  for (int i = 0; i < 4; ++i) labels.push_back(-1);
  const Shape s{1, 8, 32, 32};
  return MemorySampleSource(s, std::vector<float>(labels.size() * s.sample_size(), 0.0f), labels);
}

std::vector<std::vector<float>> state_values(Network& model) {
  std::vector<std::vector<float>> v;
  for (const auto& t : model.state_tensors()) v.push_back(t.tensor->download());
  return v;
}

}  // namespace

TEST_CASE("epochs draw samples_per_class samples of every labelled class", "[nn][trainer]") {
  Vgg16 model(device(), tiny_vgg16(8));
  TrainerOptions o;
  o.samples_per_class = 20;
  Trainer trainer(model, quiet(o));
  const MemorySampleSource source = unbalanced_source();
  const std::vector<std::size_t> ids = trainer.draw_epoch(source);
  CHECK(ids.size() == 3 * 20u);  // classes 0, 1, 3
  std::map<int, int> per_class;
  std::map<std::size_t, int> per_sample;
  for (const std::size_t id : ids) {
    ++per_class[source.label(id)];
    ++per_sample[id];
  }
  CHECK(per_class == std::map<int, int>{{0, 20}, {1, 20}, {3, 20}});
  for (const auto& [id, count] : per_sample) {
    const int label = source.label(id);
    INFO("sample " << id << " label " << label);
    if (label == 0) CHECK((count == 6 || count == 7));  // 20 of 3: floor / ceil
    if (label == 1) CHECK(count == 1);                  // 20 distinct of 50
    if (label == 3) CHECK(count == 2);                  // two full cycles of 10
  }
  // Classes are mixed, not in blocks.
  std::set<int> first_ten;
  for (int i = 0; i < 10; ++i) first_ten.insert(source.label(ids[i]));
  CHECK(first_ten.size() > 1);

  // The same seed draws the same epochs; the next epoch differs.
  Trainer again(model, quiet(o));
  CHECK(again.draw_epoch(source) == ids);
  CHECK(again.draw_epoch(source) != ids);

  o.samples_per_class = 0;  // every labelled sample once
  Trainer all(model, quiet(o));
  const auto every = all.draw_epoch(source);
  CHECK(std::set<std::size_t>(every.begin(), every.end()).size() == 63u);
  CHECK(every.size() == 63u);
}

TEST_CASE("a tiny vgg16 learns a separable pattern data set", "[nn][trainer]") {
  Vgg16Options mo = tiny_vgg16(8, true, 4);
  mo.dropout = 0.0f;  // a few dozen steps: no regularization needed
  Vgg16 model(device(), mo);
  MemorySampleSource train = pattern_dataset(8, 24, 8, 32, 11);
  MemorySampleSource validation = pattern_dataset(8, 6, 8, 32, 12);
  TrainerOptions o;
  o.epochs = 4;
  o.batch_size = 16;
  o.samples_per_class = 24;
  o.schedule = {ScheduleKind::kExponential, 0.02, 0.005};
  o.log_path = trainer_temp_path("learn.csv").string();
  int reports = 0;
  o.on_progress = [&](const TrainingProgress& p) {
    ++reports;
    CHECK(p.batches == 12u);
    CHECK(p.samples_per_second > 0);
  };
  o.progress_every = 4;
  Trainer trainer(model, o);
  const std::vector<EpochRecord> records = trainer.fit(train, &validation);
  REQUIRE(records.size() == 4u);
  for (const EpochRecord& r : records) {
    INFO("epoch " << r.epoch << " lr " << r.learning_rate << " loss " << r.loss << " acc " << r.accuracy << " val "
                  << r.validation_loss << " / " << r.validation_accuracy);
    CHECK(r.samples == 192u);
    CHECK(r.validated);
    UNSCOPED_INFO("epoch " << r.epoch << " loss " << r.loss << " acc " << r.accuracy << " val acc "
                           << r.validation_accuracy);
  }
  CHECK(records.back().loss < 0.5 * records.front().loss);
  CHECK(records.back().accuracy >= 0.6);  // chance is 0.125
  CHECK(records.back().validation_accuracy >= 0.6);
  CHECK(reports == 4 * 3);
  CHECK(trainer.state().epoch == 4);
  CHECK(trainer.state().optimizer_steps == 48u);

  std::ifstream log(o.log_path);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(log, line)) lines.push_back(line);
  REQUIRE(lines.size() == 5u);
  CHECK(lines[0].rfind("epoch,learning_rate,", 0) == 0);
  CHECK(lines[1].rfind("0,0.02,192,", 0) == 0);
  CHECK(lines[4].rfind("3,0.005,192,", 0) == 0);

  // The log reads back as the records (to the digits it keeps).
  const std::vector<EpochRecord> logged = read_training_log(o.log_path);
  REQUIRE(logged.size() == records.size());
  for (std::size_t e = 0; e < logged.size(); ++e) {
    INFO("epoch " << e);
    CHECK(logged[e].epoch == records[e].epoch);
    CHECK(logged[e].learning_rate == Approx(records[e].learning_rate).epsilon(1e-8));
    CHECK(logged[e].samples == records[e].samples);
    CHECK(logged[e].loss == Approx(records[e].loss).epsilon(1e-8));
    CHECK(logged[e].accuracy == Approx(records[e].accuracy).epsilon(1e-8));
    CHECK(logged[e].validated);
    CHECK(logged[e].validation_accuracy == Approx(records[e].validation_accuracy).epsilon(1e-8));
  }
}

TEST_CASE("the training log is read by its column names", "[nn][trainer]") {
  const std::string path = trainer_temp_path("columns.csv").string();
  const auto write = [&](const std::string& text) {
    std::ofstream out(path);
    out << text;
  };
  // Columns in another order, and an epoch without validation.
  write(
      "loss,epoch,accuracy,samples,learning_rate,seconds,validation_accuracy,validation_loss\n"
      "1.5,0,0.25,64,0.01,2.5,0.5,1.25\n"
      "1.0,1,0.5,64,0.005,2.0,,\n");
  const std::vector<EpochRecord> r = read_training_log(path);
  REQUIRE(r.size() == 2);
  CHECK(r[0].loss == 1.5);
  CHECK(r[0].learning_rate == 0.01);
  CHECK(r[0].validated);
  CHECK(r[0].validation_loss == 1.25);
  CHECK(r[0].validation_accuracy == 0.5);
  CHECK(r[1].epoch == 1);
  CHECK_FALSE(r[1].validated);
  CHECK(read_training_log(trainer_temp_path("absent.csv").string()).empty());
  write("epoch,learning_rate,samples,loss,accuracy,seconds\n0,0.01,64,1,0.5,2\n");
  CHECK_THROWS_WITH(read_training_log(path), Catch::Contains("no column validation_loss"));
  write("epoch,learning_rate,samples,loss,accuracy,seconds,validation_loss,validation_accuracy\n0,x,64,1,0.5,2,,\n");
  CHECK_THROWS_WITH(read_training_log(path), Catch::Contains("line 2"));
  write("epoch,learning_rate,samples,loss,accuracy,seconds,validation_loss,validation_accuracy\n0,0.01,64\n");
  CHECK_THROWS_WITH(read_training_log(path), Catch::Contains("has 3 cells"));
}

TEST_CASE("resuming from a checkpoint is bit-identical to an uninterrupted run", "[nn][trainer]") {
  // ResNet50 with mirroring alone: its resume rests on the same trainer state.
  const auto [architecture, mirror_probability] = GENERATE(table<Architecture, double>(
      {{Architecture::kVgg16, 0.0}, {Architecture::kVgg16, 0.5}, {Architecture::kResNet50, 0.5}}));
  INFO(architecture_name(architecture) << ", mirror_probability " << mirror_probability);
  MemorySampleSource train = pattern_dataset(8, 6, 4, 32, 21);
  TrainerOptions o;
  o.mirror_probability = mirror_probability;
  o.epochs = 3;
  o.batch_size = 16;
  o.samples_per_class = 5;  // 40 samples: batches of 16, 16, 8
  o.schedule = {ScheduleKind::kExponential, 0.02, 0.002};
  o.seed = 8;
  NetworkOptions model_options = tiny_vgg16(4, true, 6);
  model_options.architecture = architecture;

  // Uninterrupted.
  const std::unique_ptr<Network> straight_network = make_network(device(), model_options);
  Network& straight = *straight_network;
  Trainer t1(straight, quiet(o));
  t1.fit(train);

  // Two epochs, then a fresh process state resumes for the third.
  const fs::path ckpt = trainer_temp_path("resume.ckpt");
  fs::remove(ckpt);
  TrainerOptions first = o;
  first.checkpoint_path = ckpt.string();
  {
    const std::unique_ptr<Network> part = make_network(device(), model_options);
    Trainer t2(*part, quiet(first));
    t2.train_epoch(train);
    t2.train_epoch(train);
  }
  const std::unique_ptr<Network> resumed_network = make_network(device(), model_options);
  Network& resumed = *resumed_network;
  Trainer t3(resumed, quiet(first));
  t3.resume(ckpt.string());
  CHECK(t3.state().epoch == 2);
  t3.fit(train);
  CHECK(t3.state().epoch == 3);

  CHECK(state_values(resumed) == state_values(straight));
  const auto ps = straight.parameters(), pr = resumed.parameters();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    CHECK(t1.optimizer().velocity(*ps[i]).download() == t3.optimizer().velocity(*pr[i]).download());
  }
  CHECK(t3.state().optimizer_steps == t1.state().optimizer_steps);
  CHECK(t3.state().sampler_rng == t1.state().sampler_rng);
}

TEST_CASE("mirroring draws its share of the samples and changes the training", "[nn][trainer]") {
  MemorySampleSource train = pattern_dataset(8, 6, 4, 32, 21);
  TrainerOptions o;
  o.epochs = 1;
  o.batch_size = 16;
  o.samples_per_class = 5;
  o.schedule = {ScheduleKind::kConstant, 0.02, 0.02};
  std::vector<std::vector<float>> weights;
  for (const double p : {0.0, 0.5}) {
    o.mirror_probability = p;
    Vgg16 model(device(), tiny_vgg16(4, true, 6));
    Trainer t(model, quiet(o));
    t.fit(train);
    weights.push_back(state_values(model).front());
  }
  CHECK(weights[0] != weights[1]);
  Vgg16 model(device(), tiny_vgg16(4));
  o.mirror_probability = 0.25;
  Trainer t(model, quiet(o));
  const std::vector<std::int32_t> flags = t.draw_mirrors(20000);
  const double share = std::count(flags.begin(), flags.end(), 1) / 20000.0;
  CHECK(share == Approx(0.25).margin(0.02));
  o.mirror_probability = 1.5;
  CHECK_THROWS_WITH(Trainer(model, quiet(o)), Catch::Contains("mirror_probability must be in [0, 1]"));
}

TEST_CASE("resume rejects a checkpoint of other training options", "[nn][trainer]") {
  MemorySampleSource train = pattern_dataset(8, 1, 4, 32, 2);
  TrainerOptions o;
  o.epochs = 2;
  o.batch_size = 8;
  o.samples_per_class = 1;
  o.checkpoint_path = trainer_temp_path("options.ckpt").string();
  {
    Vgg16 model(device(), tiny_vgg16(4));
    Trainer t(model, quiet(o));
    t.train_epoch(train);
  }
  Vgg16 model(device(), tiny_vgg16(4));
  TrainerOptions changed = o;
  changed.batch_size = 16;
  Trainer t(model, quiet(changed));
  CHECK_THROWS_WITH(
      t.resume(o.checkpoint_path),
      Catch::Contains(o.checkpoint_path) && Catch::Contains("batch_size 8 in the checkpoint, 16 in the options"));
  TrainerOptions mirrored = o;
  mirrored.mirror_probability = 0.5;
  Trainer t_mirrored(model, quiet(mirrored));
  CHECK_THROWS_WITH(t_mirrored.resume(o.checkpoint_path),
                    Catch::Contains("mirror_probability 0 in the checkpoint, 0.5 in the options"));
  MemorySampleSource eight_channels = unbalanced_source();  // the model takes 4
  CHECK_THROWS_AS(t.train_epoch(eight_channels), patchseg::Error);
}

TEST_CASE("trainer option checks and the progress line", "[nn][trainer]") {
  Vgg16 model(device(), tiny_vgg16(4));
  TrainerOptions o;
  o.batch_size = 0;
  CHECK_THROWS_AS(Trainer(model, o), patchseg::Error);
  TrainingProgress p;
  p.epoch = 2;
  p.epochs = 200;
  p.batch = 120;
  p.batches = 625;
  p.learning_rate = 9.3e-4;
  p.loss = 1.2345;
  p.accuracy = 0.567;
  p.samples_per_second = 1234.5;
  p.eta_seconds = 3725;
  CHECK(format_progress(p) == "epoch 3/200 batch 120/625 lr 9.30e-04 loss 1.2345 acc 0.567 1234.5 samples/s ETA 1h02m");
}
