// Writes the binary seeds of the cache and checkpoint targets with the
// library's own writers, so the seeds follow the formats as they evolve
// (the *_v1 seeds beside them are the previous format, never rewritten):
//
//   fuzz_write_seeds <tests/fuzz/corpus>
//
// cache/      two tiny entries (write_cache_entry): 4 vertices, 2 channels,
//             2 x 2 grids; one with every grid cell empty
// checkpoint/ a width-0.03 VGG16 configuration with a few small tensors and
//             a velocity (write_checkpoint; capture_checkpoint would need a
//             device and writes ~45 KB of weights the reader does not need)

#include <filesystem>
#include <iostream>

#include "nn/checkpoint.hpp"
#include "pipeline/preprocess_cache.hpp"

namespace {

using namespace patchseg;
using namespace patchseg::pipeline;

CacheEntry tiny_cache_entry(bool empty_cells) {
  CacheEntry entry;
  entry.name = "tiny";
  entry.split = "train";
  entry.subset = "faust";
  entry.mesh_path = "train/tiny.obj";
  entry.fingerprint = preprocess_fingerprint(MeshInputOptions{});
  entry.num_vertices = 4;
  entry.channel_names = {"wks0", "agd"};
  entry.descriptors = {0.f, 0.25f, 0.5f, 1.f, 0.1f, 0.2f, 0.3f, 0.4f};
  entry.grids.resolution = 2;
  entry.grids.num_grids = 2;
  for (int cell = 0; cell < 2 * 4; ++cell) {
    for (int corner = 0; corner < 3; ++corner) {
      entry.grids.cell_vertices.push_back(empty_cells ? -1 : (cell + corner) % 4);
      entry.grids.cell_weights.push_back(empty_cells ? 0.f : 1.f / 3.f);
    }
  }
  entry.grids.center_vertex = {0, 1};
  entry.vertex_labels = {1, 2, 8, 0};
  return entry;
}

nn::Checkpoint tiny_checkpoint() {
  nn::Checkpoint c;
  c.model.width = 0.03;
  c.model_training_steps = 12;
  c.training.epoch = 1;
  c.training.epochs = 4;
  c.training.optimizer_steps = 12;
  c.training.samples_seen = 96;
  c.training.batch_size = 8;
  c.training.seed = 7;
  c.training.last_loss = 2.0;
  c.training.last_accuracy = 0.25;
  c.training.inputs = "{\"channels\":[\"agd\"]}";
  c.tensors.push_back({"conv1_1.bias", {1, 8, 1, 1}, std::vector<float>(8, 0.5f)});
  c.tensors.push_back({"bn1_1.running_var", {1, 8, 1, 1}, std::vector<float>(8, 1.f)});
  c.tensors.push_back({"fc8.weight", {1, 1, 8, 15}, std::vector<float>(120, -0.125f)});
  c.tensors.push_back({"conv1_1.bias.velocity", {1, 8, 1, 1}, std::vector<float>(8, 0.f)});
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " <corpus folder>\n";
    return 2;
  }
  const std::filesystem::path corpus = argv[1];
  try {
    std::filesystem::create_directories(corpus / "cache");
    std::filesystem::create_directories(corpus / "checkpoint");
    write_cache_entry((corpus / "cache" / "tiny.psc").string(), tiny_cache_entry(false));
    write_cache_entry((corpus / "cache" / "tiny_empty_cells.psc").string(), tiny_cache_entry(true));
    nn::write_checkpoint((corpus / "checkpoint" / "tiny_width_0.03.psm").string(), tiny_checkpoint());
    // Each must read back, or the seeds would only exercise error paths.
    read_cache_entry((corpus / "cache" / "tiny.psc").string());
    read_cache_entry((corpus / "cache" / "tiny_empty_cells.psc").string());
    nn::read_checkpoint((corpus / "checkpoint" / "tiny_width_0.03.psm").string());
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
