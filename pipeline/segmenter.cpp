#include "pipeline/segmenter.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <utility>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"
#include "host/eval/class_prior_adaptation.hpp"
#include "host/eval/probability_smoothing.hpp"
#include "host/mesh/mesh_simplification.hpp"
#include "pipeline/cache_sample_source.hpp"
#include "pipeline/model_inputs.hpp"
#include "pipeline/preprocess_cache.hpp"

namespace patchseg::pipeline {
namespace {

// Each vertex's most probable label and its probability; 0 and 0 for a
// vertex without probabilities (left unlabelled).
void take_vertex_labels(Segmentation& s) {
  const std::size_t n = s.probabilities.rows();
  s.vertex_labels = VertexData<int>(n);
  s.vertex_confidence = VertexData<float>(n);
  for (std::size_t v = 0; v < n; ++v) {
    const int best = s.probabilities.argmax(v);
    const float p = s.probabilities(v, best);
    s.vertex_labels[v] = p > 0 ? best + 1 : 0;
    s.vertex_confidence[v] = p;
  }
}

// The simplification budgets of `options` for a mesh of n vertices, each
// once: a budget of 0 or at least n is the mesh itself (n).
std::vector<int> distinct_budgets(const SegmentOptions& options, int n) {
  std::vector<int> budgets{options.max_vertices};
  budgets.insert(budgets.end(), options.more_max_vertices.begin(), options.more_max_vertices.end());
  for (int& budget : budgets) budget = budget == 0 ? n : std::min(budget, n);
  std::sort(budgets.begin(), budgets.end());
  budgets.erase(std::unique(budgets.begin(), budgets.end()), budgets.end());
  return budgets;
}

// Adds the probabilities of a classified mesh to `sum`, row by row: vertex v
// reads row (*representative)[v] (a simplification's), or row v without one.
void add_probabilities(const VertexProbabilities& classified, const VertexData<int>* representative,
                       VertexProbabilities& sum) {
  for (std::size_t v = 0; v < sum.rows(); ++v) {
    const float* from = classified.row(representative ? static_cast<std::size_t>((*representative)[v]) : v);
    float* to = sum.row(v);
    for (int c = 0; c < sum.classes(); ++c) to[c] += from[c];
  }
}

}  // namespace

constexpr NamedValue<GridCellsOn> kGridCellsOnNames[] = {{GridCellsOn::kHost, "host"},
                                                         {GridCellsOn::kDevice, "device"}};

std::string to_string(GridCellsOn where) { return name_of(kGridCellsOnNames, where); }

GridCellsOn parse_grid_cells_on(const std::string& name) {
  return value_named(kGridCellsOnNames, name, "grid cell rasterizer");
}

Segmenter::Member Segmenter::read_member(cl::DeviceContext& context, const std::string& path) {
  const nn::Checkpoint checkpoint = nn::read_checkpoint(path);
  ModelInputs inputs = model_inputs(checkpoint, path);
  Member member;
  member.path = path;
  member.input_options = inputs.options;
  member.channel_names = std::move(inputs.channel_names);
  member.input_fingerprint = preprocess_fingerprint(member.input_options);
  member.model = nn::make_network(context, checkpoint.model);
  nn::restore_checkpoint(checkpoint, path, *member.model, nullptr);
  return member;
}

Segmenter::Segmenter(cl::DeviceContext& context, const std::vector<std::string>& model_paths) : context_(&context) {
  if (model_paths.empty()) throw Error("no model given to segment with");
  for (const std::string& path : model_paths) {
    members_.push_back(read_member(context, path));
    if (members_.back().model->options().classes != classes()) {
      throw InputError(path, "classifies " + std::to_string(members_.back().model->options().classes) + " parts, " +
                                 members_.front().path + " " + std::to_string(classes()));
    }
  }
}

int Segmenter::classes() const { return members_.front().model->options().classes; }

VertexProbabilities Segmenter::vertex_probabilities(const TriangleMesh& mesh, const SegmentOptions& options,
                                                    int& chunks) {
  const int n = mesh.num_vertices();
  VertexProbabilities sum(static_cast<std::size_t>(n), classes());
  // Models trained on the same inputs share one computation of them.
  std::vector<std::vector<Member*>> groups;
  for (Member& member : members_) {
    auto same = std::find_if(groups.begin(), groups.end(), [&](const std::vector<Member*>& g) {
      return g.front()->input_fingerprint == member.input_fingerprint;
    });
    if (same == groups.end()) {
      groups.push_back({&member});
    } else {
      same->push_back(&member);
    }
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const std::vector<Member*>& group = groups[g];
    const MeshInputBuilder builder(mesh, group.front()->input_options, options.timings);
    const auto& values = builder.descriptors().values;
    for (const Member* member : group) {
      if (builder.descriptors().channel_names != member->channel_names) {
        throw Error("the descriptors computed for this mesh have other channels than the model " + member->path +
                    " was trained on");
      }
    }
    const int chunk = static_cast<int>(std::clamp<std::size_t>(options.max_grid_bytes / builder.grid_bytes(), 1,
                                                               static_cast<std::size_t>(std::max(n, 1))));
    for (int first = 0; first < n; first += chunk) {
      const int count = std::min(chunk, n - first);
      std::vector<CacheEntry> part(1);
      part[0].name = "segment";
      part[0].num_vertices = n;
      part[0].channel_names = group.front()->channel_names;
      part[0].descriptors.assign(values.data(), values.data() + values.size());
      part[0].vertex_labels.assign(n, 0);
      part[0].grids =
          options.grid_cells == GridCellsOn::kDevice
              ? builder.grids(first, count, device_cells(group.front()->input_options.grids.grid, options.timings))
              : builder.grids(first, count);
      StageTimer upload(options.timings, Stage::kRaster);
      CacheSampleSource source(*context_, std::move(part));
      upload.stop();
      source.time_batches(options.timings);
      std::vector<std::size_t> ids(count);
      for (int i = 0; i < count; ++i) ids[i] = i;
      float* out = sum.row(static_cast<std::size_t>(first));
      const auto predict_start = std::chrono::steady_clock::now();
      for (Member* member : group) {
        const std::vector<float> p = nn::predict(*member->model, source, ids, options.inference_chunk, options.mirror);
        for (std::size_t k = 0; k < p.size(); ++k) out[k] += p[k];
      }
      if (options.timings) {  // the forward passes: predict's time less its batches' rasterization
        const double predict = std::chrono::duration<double>(std::chrono::steady_clock::now() - predict_start).count();
        options.timings->add(Stage::kNetwork, predict - source.timed_batch_seconds());
      }
      ++chunks;
      if (options.on_progress) {
        options.on_progress(static_cast<int>(g) * n + first + count, static_cast<int>(groups.size()) * n);
      }
    }
  }
  const float scale = 1.0f / static_cast<float>(members_.size());
  for (float& p : sum.values()) p *= scale;
  return sum;
}

ClGridCells& Segmenter::device_cells(const GridOptions& grid, StageTimings* timings) {
  if (device_cells_ && device_cells_->options() == grid) return *device_cells_;
  const StageTimer timer(timings, Stage::kSetup);  // the kernel's build
  try {
    device_cells_ = std::make_unique<ClGridCells>(*context_, grid);
  } catch (const DeviceError& e) {
    throw DeviceError(std::string("--raster device: ") + e.what() + "; --raster host finds them on the host");
  }
  return *device_cells_;
}

VertexProbabilities Segmenter::refined_probabilities(const TriangleMesh& mesh, const SegmentOptions& options,
                                                     int& chunks) {
  VertexProbabilities probabilities = vertex_probabilities(mesh, options, chunks);
  const StageTimer timer(options.timings, Stage::kSmoothingAndVote);
  adapt_class_prior(probabilities, options.prior_exponent);
  smooth_vertex_probabilities(mesh, probabilities, options.smoothing_iterations);
  if (options.refiner.empty()) return probabilities;
  if (refiner_path_ != options.refiner) {
    auto refiner = std::make_unique<Refiner>(*context_, options.refiner);
    if (refiner->classes() != classes())
      throw InputError(options.refiner, "the refiner has " + std::to_string(refiner->classes()) +
                                            " classes, the model " + std::to_string(classes()));
    refiner_ = std::move(refiner);
    refiner_path_ = options.refiner;
  }
  return refiner_->refine(mesh, probabilities);
}

Segmentation Segmenter::segment(const TriangleMesh& mesh, const Triangles& vote_faces, const SegmentOptions& options) {
  if (options.part_boundaries && options.face_vote == FaceVote::kMajority)
    throw UsageError("the part-graph labelling needs the probability face vote, not the majority vote");
  const int n = mesh.num_vertices();
  const int classes = this->classes();
  Segmentation result;
  result.probabilities = VertexProbabilities(static_cast<std::size_t>(n), classes);
  const std::vector<int> budgets = distinct_budgets(options, n);
  for (const int budget : budgets) {
    if (budget == n) {
      result.classified_vertices = n;
      add_probabilities(refined_probabilities(mesh, options, result.chunks), nullptr, result.probabilities);
      continue;
    }
    StageTimer simplification(options.timings, Stage::kSimplify);
    const MeshSimplification simplified = simplify_mesh(mesh, budget);
    simplification.stop();
    result.classified_vertices = std::max(result.classified_vertices, simplified.mesh.num_vertices());
    add_probabilities(refined_probabilities(simplified.mesh, options, result.chunks), &simplified.representative,
                      result.probabilities);
  }
  const float scale = 1.0f / static_cast<float>(budgets.size());
  for (float& p : result.probabilities.values()) p *= scale;
  const StageTimer vote(options.timings, Stage::kSmoothingAndVote);
  take_vertex_labels(result);
  if (options.face_vote == FaceVote::kMajority) {
    const VertexData<double> confidence(
        std::vector<double>(result.vertex_confidence.begin(), result.vertex_confidence.end()));
    result.face_labels = vote_face_labels(vote_faces, result.vertex_labels, options.vote, confidence);
    return result;
  }
  FaceProbabilities face_probabilities = mean_corner_probabilities(vote_faces, result.probabilities);
  smooth_face_probabilities(TriangleMesh{mesh.vertices, vote_faces}, face_probabilities,
                            options.face_smoothing_iterations);
  if (options.part_boundaries) {
    result.face_labels = label_faces_on_part_graph(TriangleMesh{mesh.vertices, vote_faces}, face_probabilities,
                                                   *options.part_boundaries, options.part_graph);
    return result;
  }
  result.face_labels = FaceData<int>(face_probabilities.rows());
  for (std::size_t f = 0; f < face_probabilities.rows(); ++f) result.face_labels[f] = face_probabilities.argmax(f) + 1;
  return result;
}

Segmentation Segmenter::segment(const ValidatedMesh& mesh, const SegmentOptions& options) {
  StageTimer body_timer(options.timings, Stage::kRead);
  const BodyMesh body = extract_body(mesh, options.body);
  body_timer.stop();
  Segmentation result = segment(body.mesh, body.vote_faces, options);
  const StageTimer carry_timer(options.timings, Stage::kSmoothingAndVote);
  InputLabels labels = carry_to_input(mesh, body, result.probabilities, result.face_labels, options.label_left_out);
  result.probabilities = std::move(labels.probabilities);
  result.face_labels = std::move(labels.face_labels);
  take_vertex_labels(result);
  result.body = body.counts;
  return result;
}

void check_model_files(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) {
    if (!std::filesystem::exists(path))
      throw InputError(path, "no such model (train one with patchseg train, or pass --model)");
  }
}

std::vector<std::string> mesh_warnings(const ValidatedMesh& mesh) {
  std::vector<std::string> lines;
  for (const MeshIssue& issue : mesh.issues) {
    if (issue.problem != MeshProblem::kIsolatedVertex && issue.problem != MeshProblem::kSeveralComponents)
      lines.push_back(describe(issue));
  }
  return lines;
}

std::string body_warning(const BodyCounts& body, bool label_left_out) {
  if (!body.complete())
    return "warning: " + describe_left_out(body, label_left_out
                                                     ? "took the labels of the nearest point of the body surface"
                                                     : "left unlabelled (label 0)");
  if (body.components > 1)
    return "warning: the body is " + std::to_string(body.components) + " components, segmented together";
  return {};
}

}  // namespace patchseg::pipeline
