#include "nn/segmenter.hpp"

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "host/core/error.hpp"
#include "host/eval/probability_smoothing.hpp"
#include "host/mesh/mesh_simplification.hpp"
#include "host/pipeline/preprocess_cache.hpp"
#include "nn/cache_sample_source.hpp"
#include "nn/checkpoint.hpp"

namespace patchseg::nn {

std::string default_model_path() {
  const char* env = std::getenv("PATCHSEG_MODEL");
  if (env != nullptr && *env != '\0') return env;
  return PATCHSEG_DEFAULT_MODEL;
}

Segmenter::Segmenter(cl::DeviceContext& context, const std::string& model_path)
    : context_(&context), model_path_(model_path) {
  const Checkpoint checkpoint = read_checkpoint(model_path);
  if (checkpoint.training.inputs.empty()) {
    throw InputError(model_path, "the model carries no preprocess options (train it with patchseg train)");
  }
  try {
    const nlohmann::json inputs = nlohmann::json::parse(checkpoint.training.inputs);
    input_options_ = mesh_input_options_from_fingerprint(inputs.at("preprocess").dump());
    channel_names_ = inputs.at("channels").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(model_path, std::string("malformed inputs record: ") + e.what());
  } catch (const Error& e) {
    throw InputError(model_path, e.what());
  }
  if (static_cast<int>(channel_names_.size()) != checkpoint.model.input_channels ||
      input_options_.grids.grid.resolution != checkpoint.model.input_size) {
    throw InputError(model_path, "its inputs record disagrees with the model's input shape");
  }
  model_ = std::make_unique<Vgg16>(context, checkpoint.model);
  restore_checkpoint(checkpoint, model_path, *model_, nullptr);
}

std::vector<float> Segmenter::vertex_probabilities(const TriangleMesh& mesh, const SegmentOptions& options,
                                                   int& chunks) {
  const int n = mesh.num_vertices();
  const MeshInputBuilder builder(mesh, input_options_);
  if (builder.descriptors().channel_names != channel_names_) {
    throw Error("segment: the descriptors computed for this mesh have other channels than the model " +
                model_path_ + " was trained on");
  }
  const int classes = model_->options().classes;
  const int chunk = static_cast<int>(std::clamp<std::size_t>(options.max_grid_bytes / builder.grid_bytes(), 1,
                                                              static_cast<std::size_t>(std::max(n, 1))));
  std::vector<float> probabilities(static_cast<std::size_t>(n) * classes);
  const auto& values = builder.descriptors().values;
  for (int first = 0; first < n; first += chunk) {
    const int count = std::min(chunk, n - first);
    std::vector<CacheEntry> part(1);
    part[0].name = "segment";
    part[0].num_vertices = n;
    part[0].channel_names = channel_names_;
    part[0].descriptors.assign(values.data(), values.data() + values.size());
    part[0].vertex_labels.assign(n, 0);
    part[0].grids = builder.grids(first, count);
    CacheSampleSource source(*context_, std::move(part));
    std::vector<std::size_t> ids(count);
    for (int i = 0; i < count; ++i) ids[i] = i;
    const std::vector<float> p = predict(*model_, source, ids, options.inference_chunk);
    std::copy(p.begin(), p.end(), probabilities.begin() + static_cast<std::ptrdiff_t>(first) * classes);
    ++chunks;
    if (options.on_progress) options.on_progress(first + count, n);
  }
  return probabilities;
}

Segmentation Segmenter::segment(const TriangleMesh& mesh, const Triangles& vote_faces,
                                const SegmentOptions& options) {
  const int n = mesh.num_vertices();
  const int classes = model_->options().classes;
  Segmentation result;
  result.classes = classes;
  if (options.max_vertices > 0 && n > options.max_vertices) {
    const MeshSimplification simplified = simplify_mesh(mesh, options.max_vertices);
    result.classified_vertices = simplified.mesh.num_vertices();
    std::vector<float> coarse = vertex_probabilities(simplified.mesh, options, result.chunks);
    smooth_vertex_probabilities(simplified.mesh, coarse, classes, options.smoothing_iterations);
    result.probabilities.resize(static_cast<std::size_t>(n) * classes);
    for (int v = 0; v < n; ++v) {
      std::copy_n(coarse.begin() + static_cast<std::ptrdiff_t>(simplified.representative[v]) * classes, classes,
                  result.probabilities.begin() + static_cast<std::ptrdiff_t>(v) * classes);
    }
  } else {
    result.classified_vertices = n;
    result.probabilities = vertex_probabilities(mesh, options, result.chunks);
    smooth_vertex_probabilities(mesh, result.probabilities, classes, options.smoothing_iterations);
  }
  result.vertex_labels = VertexData<int>(n);
  result.vertex_confidence = VertexData<float>(n);
  VertexData<double> confidence(n);
  const std::vector<int> best = argmax_rows(result.probabilities, classes);
  for (int v = 0; v < n; ++v) {
    result.vertex_labels[v] = best[v] + 1;
    result.vertex_confidence[v] = result.probabilities[static_cast<std::size_t>(v) * classes + best[v]];
    confidence[v] = result.vertex_confidence[v];
  }
  result.face_labels = vote_face_labels(vote_faces, result.vertex_labels, options.vote, confidence);
  return result;
}

}  // namespace patchseg::nn
