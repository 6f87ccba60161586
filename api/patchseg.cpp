// The public API (include/patchseg/patchseg.hpp) over the pipeline layer:
// the same steps as `patchseg segment` (tools/commands/segment_command.cpp).

#include "patchseg/patchseg.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <new>
#include <utility>

#include "host/cl/device_context.hpp"
#include "host/core/error.hpp"
#include "host/core/file_context.hpp"
#include "host/dataset/body_part_label.hpp"
#include "host/eval/face_vote.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "pipeline/segmentation_files.hpp"
#include "pipeline/segmenter.hpp"
#include "tools/runtime_settings.hpp"

namespace patchseg::api {
namespace {

// Runs work(), turning the library's errors into api::Error of the category
// whose exit code `patchseg` gives them (tools/patchseg.cpp).
template <typename Work>
decltype(auto) translating_errors(Work&& work) {
  try {
    return std::forward<Work>(work)();
  } catch (const api::Error&) {
    throw;
  } catch (const UsageError& e) {
    throw Error(ErrorKind::kUsage, e.what());
  } catch (const InputError& e) {
    throw Error(ErrorKind::kInput, e.what());
  } catch (const DegenerateMeshError& e) {
    throw Error(ErrorKind::kInput, e.what());
  } catch (const DeviceError& e) {
    throw Error(ErrorKind::kDevice, e.what());
  } catch (const std::bad_alloc&) {
    throw Error(ErrorKind::kInput, "not enough memory for this input");
  } catch (const std::exception& e) {
    throw Error(ErrorKind::kInternal, e.what());
  }
}

// The file of this library, links resolved: the loader may have found it
// through one (/lib/libpatchseg.so.0 is /usr/lib/libpatchseg.so.0.1.0 on
// Debian, where /lib links to /usr/lib).
std::filesystem::path library_file() {
  static const char kAnchor = 0;
  Dl_info info{};
  if (dladdr(&kAnchor, &info) == 0 || info.dli_fname == nullptr) {
    throw patchseg::Error("cannot find the file of libpatchseg (dladdr)");
  }
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::canonical(info.dli_fname, ec);
  if (ec) throw patchseg::Error(std::string("cannot resolve the file of libpatchseg, ") + info.dli_fname);
  return file;
}

// The model without SegmenterOptions::models: PATCHSEG_MODEL, else the one
// installed with the library, <folder of libpatchseg>/PATCHSEG_DATA_FROM_LIBRARY
// (the build tree has the same layout).
std::string default_model(const tools::RuntimeSettings& settings) {
  if (!settings.model.empty()) return settings.model;
  const std::filesystem::path path =
      (library_file().parent_path() / PATCHSEG_DATA_FROM_LIBRARY / "models" / "default.psm").lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path.string(),
                     "bundled model not found (looked for share/patchseg/models/default.psm of the library's "
                     "prefix); name one in SegmenterOptions::models or set PATCHSEG_MODEL");
  }
  return path.string();
}

// The process-wide settings of the environment (GEMM backend, OpenBLAS
// kernels), applied once, as the command line does at start.
const tools::RuntimeSettings& runtime_settings() {
  static const tools::RuntimeSettings settings = [] {
    tools::RuntimeSettings read = tools::read_runtime_settings();
    tools::apply_runtime_settings(read);
    return read;
  }();
  return settings;
}

void require(bool condition, const std::string& problem) {
  if (!condition) throw UsageError(problem);
}

pipeline::SegmentOptions pipeline_options(const SegmentOptions& o) {
  require(o.max_vertices == 0 || o.max_vertices >= 4, "max_vertices must be 0 (never simplify) or at least 4");
  require(o.smoothing_iterations >= 0 && o.face_smoothing_iterations >= 0, "smoothing iterations must be >= 0");
  require(o.prior_exponent >= 0 && o.prior_exponent <= 10, "prior_exponent must be in 0..10");
  require(o.min_component_share >= 0 && o.min_component_share <= 1, "min_component_share must be in 0..1");
  require(o.max_grid_memory_mib >= 1 && o.max_grid_memory_mib <= (std::size_t{1} << 20),
          "max_grid_memory_mib must be in 1..1048576");
  pipeline::SegmentOptions options;
  options.max_vertices = o.max_vertices;
  options.smoothing_iterations = o.smoothing_iterations;
  options.prior_exponent = o.prior_exponent;
  options.mirror = o.mirror_average ? nn::TestTimeMirror::kAverage : nn::TestTimeMirror::kOff;
  options.face_vote =
      o.face_vote == FaceVote::kMajority ? patchseg::FaceVote::kMajority : patchseg::FaceVote::kProbability;
  options.face_smoothing_iterations = o.face_smoothing_iterations;
  options.vote.tie_break = o.tie_break == TieBreak::kConfident ? VoteTieBreak::kMostConfident : VoteTieBreak::kRandom;
  options.body.min_component_share = o.min_component_share;
  options.label_left_out = o.label_left_out;
  options.max_grid_bytes = o.max_grid_memory_mib << 20;
  options.on_progress = o.on_progress;
  return options;
}

}  // namespace

Error::Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}

std::string body_part_name(int label) {
  if (label == 0) return "unlabelled";
  return translating_errors([&] {
    if (!is_body_part_label(label)) throw UsageError("body part label " + std::to_string(label) + " outside 0..8");
    return patchseg::body_part_name(label);
  });
}

struct Mesh::Impl {
  ValidatedMesh mesh;
};

namespace detail {
struct Access {
  static Mesh make(ValidatedMesh mesh) { return Mesh(std::make_unique<Mesh::Impl>(Mesh::Impl{std::move(mesh)})); }
  static const ValidatedMesh& validated(const Mesh& mesh) { return mesh.impl_->mesh; }
};
}  // namespace detail

Mesh::Mesh(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Mesh::Mesh(Mesh&&) noexcept = default;
Mesh& Mesh::operator=(Mesh&&) noexcept = default;
Mesh::~Mesh() = default;

Mesh Mesh::read(const std::string& path) {
  return translating_errors([&] { return detail::Access::make(load_mesh(path)); });
}

Mesh Mesh::from_arrays(const std::vector<double>& vertices, const std::vector<int>& faces, const std::string& name) {
  return translating_errors([&] {
    if (vertices.size() % 3 != 0 || faces.size() % 3 != 0) {
      throw InputError(name, std::to_string(vertices.size()) + " vertex coordinates and " +
                                 std::to_string(faces.size()) + " face indices are not whole rows of 3");
    }
    PolygonSoup soup;
    for (std::size_t i = 0; i < vertices.size(); i += 3) {
      soup.points.emplace_back(vertices[i], vertices[i + 1], vertices[i + 2]);
    }
    for (std::size_t i = 0; i < faces.size(); i += 3) soup.polygons.push_back({faces[i], faces[i + 1], faces[i + 2]});
    return detail::Access::make(validate_mesh(soup, name));
  });
}

const std::string& Mesh::name() const { return impl_->mesh.path; }
std::size_t Mesh::num_vertices() const { return static_cast<std::size_t>(impl_->mesh.input.num_vertices()); }
std::size_t Mesh::num_faces() const { return static_cast<std::size_t>(impl_->mesh.input.num_faces()); }

std::vector<double> Mesh::vertices() const {
  const Positions& v = impl_->mesh.input.vertices;
  return {v.data(), v.data() + v.size()};
}

std::vector<int> Mesh::faces() const {
  const Triangles& f = impl_->mesh.input.faces;
  return {f.data(), f.data() + f.size()};
}

std::vector<std::string> Mesh::issues() const {
  std::vector<std::string> lines;
  for (const MeshIssue& issue : impl_->mesh.issues) lines.push_back(describe(issue));
  return lines;
}

SegmentOptions::SegmentOptions() {
  const pipeline::SegmentOptions defaults;
  max_vertices = defaults.max_vertices;
  smoothing_iterations = defaults.smoothing_iterations;
  prior_exponent = defaults.prior_exponent;
  mirror_average = defaults.mirror == nn::TestTimeMirror::kAverage;
  face_vote = defaults.face_vote == patchseg::FaceVote::kMajority ? FaceVote::kMajority : FaceVote::kProbability;
  face_smoothing_iterations = defaults.face_smoothing_iterations;
  tie_break = defaults.vote.tie_break == VoteTieBreak::kMostConfident ? TieBreak::kConfident : TieBreak::kRandom;
  min_component_share = defaults.body.min_component_share;
  label_left_out = defaults.label_left_out;
  max_grid_memory_mib = defaults.max_grid_bytes >> 20;
}

struct Segmenter::Impl {
  explicit Impl(const SegmenterOptions& options)
      : context(cl::DeviceContext::from_options(runtime_settings().device_options(options.device))),
        models(options.models.empty() ? std::vector{default_model(runtime_settings())} : options.models),
        segmenter(context, models) {}

  cl::DeviceContext context;
  std::vector<std::string> models;
  pipeline::Segmenter segmenter;  // reads `context`, declared before it
};

Segmenter::Segmenter(const SegmenterOptions& options)
    : impl_(translating_errors([&] { return std::make_unique<Impl>(options); })) {}
Segmenter::Segmenter(Segmenter&&) noexcept = default;
Segmenter& Segmenter::operator=(Segmenter&&) noexcept = default;
Segmenter::~Segmenter() = default;

int Segmenter::classes() const { return impl_->segmenter.classes(); }
const std::vector<std::string>& Segmenter::models() const { return impl_->models; }

Segmentation Segmenter::segment(const Mesh& mesh, const SegmentOptions& options) {
  return translating_errors([&] {
    const ValidatedMesh& validated = detail::Access::validated(mesh);
    const pipeline::SegmentOptions o = pipeline_options(options);
    pipeline::Segmentation s = naming_file(validated.path, [&] { return impl_->segmenter.segment(validated, o); });
    Segmentation out;
    out.classes = s.probabilities.classes();
    out.face_probabilities = mean_corner_probabilities(validated.input.faces, s.probabilities).values();
    out.vertex_probabilities = std::move(s.probabilities.values());
    out.vertex_labels = std::move(s.vertex_labels.values());
    out.vertex_confidence = std::move(s.vertex_confidence.values());
    out.face_labels = std::move(s.face_labels.values());
    out.classified_vertices = s.classified_vertices;
    out.chunks = s.chunks;
    if (std::string warning = pipeline::body_warning(s.body, o.label_left_out); !warning.empty()) {
      out.warnings.push_back(std::move(warning));
    }
    return out;
  });
}

void write_outputs(const std::string& out, const Mesh& mesh, const Segmentation& segmentation,
                   const OutputOptions& options) {
  translating_errors([&] {
    require(segmentation.vertex_labels.size() == mesh.num_vertices() &&
                segmentation.vertex_confidence.size() == mesh.num_vertices() &&
                segmentation.face_labels.size() == mesh.num_faces(),
            "the segmentation of " + std::to_string(segmentation.vertex_labels.size()) + " vertices and " +
                std::to_string(segmentation.face_labels.size()) + " faces is not of " + mesh.name() + " (" +
                std::to_string(mesh.num_vertices()) + " vertices, " + std::to_string(mesh.num_faces()) + " faces)");
    require(options.image_size >= 64 && options.image_size <= 4096, "image_size must be in 64..4096");
    pipeline::Segmentation s;
    s.vertex_labels = VertexData<int>(segmentation.vertex_labels);
    s.vertex_confidence = VertexData<float>(segmentation.vertex_confidence);
    s.face_labels = FaceData<int>(segmentation.face_labels);
    pipeline::write_segmentation_files(out, detail::Access::validated(mesh), s, {options.picture, options.image_size});
  });
}

}  // namespace patchseg::api
