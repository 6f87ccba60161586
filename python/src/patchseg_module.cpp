// The patchseg Python module (patchseg._patchseg): segmentation, shape
// descriptors, geodesics, mesh files and training runs over the pipeline
// layer, NumPy arrays in and out, the library's errors as Python exceptions.
// An entry point like the command line: it reads the environment once, at
// import (tools/runtime_settings.hpp).

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/variant.h>
#include <nanobind/stl/vector.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include "host/cl/device_context.hpp"
#include "host/core/error.hpp"
#include "host/core/file_context.hpp"
#include "host/dataset/body_part_label.hpp"
#include "host/descriptors/descriptor_normalization.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "host/mesh/mesh_writer.hpp"
#include "pipeline/mesh_features.hpp"
#include "pipeline/mesh_geodesic.hpp"
#include "pipeline/segmentation_files.hpp"
#include "pipeline/segmenter.hpp"
#include "pipeline/training_run.hpp"
#include "python/src/numpy_arrays.hpp"
#include "tools/runtime_settings.hpp"

namespace patchseg::python {
namespace {

// n x 3 vertex positions and m x 3 vertex indices as the functions take them
// (other float and integer dtypes are converted, as are non-contiguous arrays).
using VertexArray = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using FaceArray = nb::ndarray<const std::int64_t, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
template <typename T>
using ElementArray = nb::ndarray<const T, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
// A mesh argument: a file, or the vertices of the faces given beside them.
using MeshArgument = std::variant<std::filesystem::path, VertexArray>;

// One file or several (a model ensemble, pooled caches).
using PathArgument = std::variant<std::filesystem::path, std::vector<std::filesystem::path>>;

std::vector<std::string> paths_of(const PathArgument& argument) {
  if (const auto* one = std::get_if<std::filesystem::path>(&argument)) return {one->string()};
  std::vector<std::string> paths;
  for (const std::filesystem::path& path : std::get<std::vector<std::filesystem::path>>(argument))
    paths.push_back(path.string());
  return paths;
}

// What messages call a mesh given as arrays, as they call a file by its path.
constexpr const char* kArrayMeshName = "<arrays>";

struct ExceptionTypes {
  PyObject* error = nullptr;
  PyObject* usage = nullptr;
  PyObject* input = nullptr;
  PyObject* device = nullptr;
};
ExceptionTypes exception_types;

void raise_input_error(const InputError& e) {
  nb::object error = nb::steal(PyObject_CallFunction(exception_types.input, "s", e.what()));
  if (!error.is_valid()) return;  // the call's own error stands
  error.attr("path") = e.path();
  PyErr_SetObject(exception_types.input, error.ptr());
}

void translate_error(const std::exception_ptr& error, void*) {
  try {
    std::rethrow_exception(error);
  } catch (const UsageError& e) {
    PyErr_SetString(exception_types.usage, e.what());
  } catch (const InputError& e) {
    raise_input_error(e);
  } catch (const DeviceError& e) {
    PyErr_SetString(exception_types.device, e.what());
  } catch (const Error& e) {
    PyErr_SetString(exception_types.error, e.what());
  }
}

// The environment, read at import; the bundled share/ folder, set by the
// package's __init__.py.
struct ModuleState {
  tools::RuntimeSettings settings;
  std::filesystem::path bundled_data;
};
ModuleState& state() {
  static ModuleState s;
  return s;
}

std::string default_model() {
  if (!state().settings.model.empty()) return state().settings.model;
  return (state().bundled_data / "models" / "default.psm").string();
}

// parse(value), a choice among names; the library's Error for an unknown one
// becomes a UsageError naming the argument.
template <typename Parse>
auto parsed_argument(const char* argument, const std::string& value, Parse parse) {
  try {
    return parse(value);
  } catch (const UsageError&) {
    throw;
  } catch (const Error& e) {
    throw UsageError(std::string(argument) + "=" + value + ": " + e.what());
  }
}

ValidatedMesh mesh_of_arrays(const VertexArray& vertices, const FaceArray& faces, const std::string& name) {
  PolygonSoup soup;
  const double* v = vertices.data();
  soup.points.reserve(vertices.shape(0));
  for (std::size_t i = 0; i < vertices.shape(0); ++i) soup.points.emplace_back(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  const std::int64_t* f = faces.data();
  soup.polygons.reserve(faces.shape(0));
  for (std::size_t i = 0; i < faces.shape(0); ++i) {
    std::vector<int> polygon(3);
    // An index past int's range is out of range for any mesh: -1 lets
    // validation report it as such.
    for (int k = 0; k < 3; ++k) {
      const std::int64_t index = f[3 * i + k];
      polygon[k] = index >= 0 && index <= std::numeric_limits<int>::max() ? static_cast<int>(index) : -1;
    }
    soup.polygons.push_back(std::move(polygon));
  }
  nb::gil_scoped_release unlocked;
  return validate_mesh(soup, name);
}

// The mesh of a file (read without the GIL) or of arrays.
ValidatedMesh mesh_of(const MeshArgument& mesh, const std::optional<FaceArray>& faces, const std::string& name) {
  if (const auto* path = std::get_if<std::filesystem::path>(&mesh)) {
    if (faces) throw UsageError("faces given with the mesh file " + path->string() + ", which has its own");
    nb::gil_scoped_release unlocked;
    return load_mesh(path->string());
  }
  if (!faces) throw UsageError("vertices given without faces: pass faces (m x 3 vertex indices) or a mesh file");
  return mesh_of_arrays(std::get<VertexArray>(mesh), *faces, name);
}

template <typename T>
std::vector<T> values_of(const ElementArray<T>& array) {
  return std::vector<T>(array.data(), array.data() + array.shape(0));
}

void warn(const std::string& path, const std::string& line) {
  if (PyErr_WarnEx(PyExc_UserWarning, (path + ": " + line).c_str(), 1) != 0) throw nb::python_error();
}

// Raises the exception of a pending signal (Ctrl-C): called back, with the
// GIL, by computations that run without it, so that they can be stopped.
void check_signals() {
  if (PyErr_CheckSignals() != 0) throw nb::python_error();
}

// ---------------------------------------------------------------- segmentation

struct SegmentedMesh {
  ValidatedMesh mesh;
  pipeline::Segmentation segmentation;
  std::vector<std::string> warnings;
};

// A segmentation's arrays: views of the C++ result, which each keeps alive
// (their capsule owns it, so they are returned by the automatic policy, not
// tied to this object).
class SegmentationResult {
 public:
  explicit SegmentationResult(std::shared_ptr<const SegmentedMesh> held) : held_(std::move(held)) {}

  nb::ndarray<nb::numpy, const int> vertex_labels() const {
    const auto& labels = held_->segmentation.vertex_labels;
    return array_view(labels.data(), labels.size(), 0, held_);
  }
  nb::ndarray<nb::numpy, const int> face_labels() const {
    const auto& labels = held_->segmentation.face_labels;
    return array_view(labels.data(), labels.size(), 0, held_);
  }
  nb::ndarray<nb::numpy, const float> probabilities() const {
    const auto& p = held_->segmentation.probabilities;
    return array_view(p.values().data(), p.rows(), static_cast<std::size_t>(p.classes()), held_);
  }
  nb::ndarray<nb::numpy, const float> vertex_confidence() const {
    const auto& c = held_->segmentation.vertex_confidence;
    return array_view(c.data(), c.size(), 0, held_);
  }
  int classified_vertices() const { return held_->segmentation.classified_vertices; }
  int chunks() const { return held_->segmentation.chunks; }
  const std::vector<std::string>& warnings() const { return held_->warnings; }
  nb::dict body() const {
    const pipeline::BodyCounts& b = held_->segmentation.body;
    nb::dict d;
    d["components"] = b.components;
    d["vertices"] = b.vertices;
    d["faces"] = b.faces;
    d["debris_components"] = b.debris_components;
    d["debris_faces"] = b.debris_faces;
    d["debris_area_share"] = b.debris_area_share;
    d["stray_vertices"] = b.stray_vertices;
    return d;
  }

  void write(const std::filesystem::path& out, bool picture, int image_size) const {
    pipeline::check_segmentation_output(out.string());
    nb::gil_scoped_release unlocked;
    pipeline::write_segmentation_files(out.string(), held_->mesh, held_->segmentation, {picture, image_size});
  }

 private:
  std::shared_ptr<const SegmentedMesh> held_;
};

// The options of `patchseg segment`, as keyword arguments with its defaults.
struct SegmentArguments {
  int max_vertices;
  int smoothing;
  double prior_exponent;
  std::string face_vote;
  int face_smoothing;
  std::string mirror;
  std::string tie_break;
  std::size_t max_grid_memory;  // MiB
  double min_component_share;
  bool unlabelled_debris;
  std::optional<nb::callable> progress;
  std::string name;
};

auto segment_keywords() {
  const pipeline::SegmentOptions d;
  return std::make_tuple(
      nb::arg("max_vertices") = d.max_vertices, nb::arg("smoothing") = d.smoothing_iterations,
      nb::arg("prior_exponent") = d.prior_exponent, nb::arg("face_vote") = to_string(d.face_vote),
      nb::arg("face_smoothing") = d.face_smoothing_iterations, nb::arg("mirror") = nn::to_string(d.mirror),
      nb::arg("tie_break") = to_string(d.vote.tie_break), nb::arg("max_grid_memory") = d.max_grid_bytes >> 20,
      nb::arg("min_component_share") = d.body.min_component_share, nb::arg("unlabelled_debris") = !d.label_left_out,
      nb::arg("progress") = nb::none(), nb::arg("name") = kArrayMeshName);
}

pipeline::SegmentOptions segment_options(const SegmentArguments& a) {
  pipeline::SegmentOptions o;
  o.max_vertices = a.max_vertices;
  o.smoothing_iterations = a.smoothing;
  o.prior_exponent = a.prior_exponent;
  o.face_vote = parsed_argument("face_vote", a.face_vote, parse_face_vote);
  o.face_smoothing_iterations = a.face_smoothing;
  o.mirror = parsed_argument("mirror", a.mirror, nn::parse_test_time_mirror);
  o.vote.tie_break = parsed_argument("tie_break", a.tie_break, parse_vote_tie_break);
  o.max_grid_bytes = a.max_grid_memory << 20;
  o.body.min_component_share = a.min_component_share;
  o.label_left_out = !a.unlabelled_debris;
  // Shared, so that copies of the callback made without the GIL leave the
  // Python object's reference count alone.
  o.on_progress = [progress = std::make_shared<std::optional<nb::callable>>(a.progress)](int done, int total) {
    nb::gil_scoped_acquire locked;
    check_signals();
    if (*progress) (**progress)(done, total);
  };
  return o;
}

// A device and the models on it, kept for any number of meshes.
class ModelSegmenter {
 public:
  ModelSegmenter(const std::optional<PathArgument>& models, const std::string& device)
      : models_(models ? paths_of(*models) : std::vector{default_model()}) {
    if (models_.empty()) throw UsageError("model: give a model checkpoint, several, or None for the default");
    pipeline::check_model_files(models_);
    nb::gil_scoped_release unlocked;
    context_ =
        std::make_unique<cl::DeviceContext>(cl::DeviceContext::from_options(state().settings.device_options(device)));
    segmenter_ = std::make_unique<pipeline::Segmenter>(*context_, models_);
  }

  SegmentationResult segment(const MeshArgument& mesh, const std::optional<FaceArray>& faces,
                             const SegmentArguments& arguments) {
    const pipeline::SegmentOptions options = segment_options(arguments);
    auto held = std::make_shared<SegmentedMesh>();
    held->mesh = mesh_of(mesh, faces, arguments.name);
    const std::string& path = held->mesh.path;
    {
      nb::gil_scoped_release unlocked;
      held->segmentation = naming_file(path, [&] { return segmenter_->segment(held->mesh, options); });
    }
    held->warnings = pipeline::mesh_warnings(held->mesh);
    const std::string body_warning = pipeline::body_warning(held->segmentation.body, options.label_left_out);
    if (!body_warning.empty()) held->warnings.push_back(body_warning);
    for (const std::string& line : held->warnings) warn(path, line);
    return SegmentationResult(std::move(held));
  }

  const std::vector<std::string>& models() const { return models_; }
  int classes() const { return segmenter_->classes(); }

 private:
  std::vector<std::string> models_;
  std::unique_ptr<cl::DeviceContext> context_;
  std::unique_ptr<pipeline::Segmenter> segmenter_;
};

// Binds fn(mesh, faces, <keywords>..., SegmentArguments fields) as `name`.
template <typename Scope, typename Fn, typename... Leading>
void def_segment(Scope& scope, const char* name, Fn fn, const char* doc, Leading... leading) {
  std::apply([&](auto... keywords) { scope.def(name, fn, leading..., keywords..., doc); }, segment_keywords());
}

SegmentArguments segment_arguments(int max_vertices, int smoothing, double prior_exponent, std::string face_vote,
                                   int face_smoothing, std::string mirror, std::string tie_break,
                                   std::size_t max_grid_memory, double min_component_share, bool unlabelled_debris,
                                   std::optional<nb::callable> progress, std::string name) {
  return {max_vertices,        smoothing,         prior_exponent,       std::move(face_vote),
          face_smoothing,      std::move(mirror), std::move(tie_break), max_grid_memory,
          min_component_share, unlabelled_debris, std::move(progress),  std::move(name)};
}

constexpr const char* kSegmentDoc =
    "Body-part labels of a mesh: a file (OBJ, OFF, PLY, STL) or vertices (n x 3) and faces (m x 3), with the "
    "options of `patchseg segment`. Returns a Segmentation.";

// ---------------------------------------------------------------- training

pipeline::TrainingRunResult train(const PathArgument& cache, const std::filesystem::path& out,
                                  const std::optional<std::filesystem::path>& init, const std::string& recipe,
                                  const std::string& schedule, double width, int epochs, int samples_per_class,
                                  double lr_start, double lr_end, int batch, bool batch_norm, float dropout,
                                  double validation_fraction, double validation_offset, std::size_t validation_samples,
                                  double mirror, std::uint64_t seed, bool resume, const std::string& device,
                                  std::size_t progress_every, std::optional<nb::callable> progress,
                                  std::optional<nb::callable> on_message, const std::string& arch) {
  pipeline::TrainingRunOptions o;
  o.caches = paths_of(cache);
  if (o.caches.empty() && !resume) throw UsageError("cache: give the preprocess cache to train on");
  o.out = out.string();
  if (init) o.init = init->string();
  o.recipe = recipe;
  o.arch = arch;
  o.schedule = schedule;
  o.width = width;
  o.epochs = epochs;
  o.samples_per_class = samples_per_class;
  o.lr_start = lr_start;
  o.lr_end = lr_end;
  o.batch = batch;
  o.batch_norm = batch_norm;
  o.dropout = dropout;
  o.validation_fraction = validation_fraction;
  o.validation_offset = validation_offset;
  o.validation_samples = validation_samples;
  o.mirror = mirror;
  o.seed = seed;
  o.resume = resume;
  o.device = state().settings.device_options(device);
  o.progress_every = progress_every;
  pipeline::TrainingRunCallbacks callbacks;
  // Each report gives Ctrl-C a chance; without a callback the trainer's own
  // line goes to stderr, as on the command line.
  // (The callables are shared, so that copies made without the GIL leave
  // their reference counts alone.)
  callbacks.on_progress =
      [progress = std::make_shared<std::optional<nb::callable>>(std::move(progress))](const nn::TrainingProgress& p) {
        nb::gil_scoped_acquire locked;
        check_signals();
        if (*progress)
          (**progress)(p);
        else
          PySys_FormatStderr("%s\n", nn::format_progress(p).c_str());
      };
  if (on_message) {
    callbacks.on_message = [on_message =
                                std::make_shared<nb::callable>(std::move(*on_message))](const std::string& line) {
      nb::gil_scoped_acquire locked;
      (*on_message)(line);
    };
  }
  nb::gil_scoped_release unlocked;
  return pipeline::run_training(std::move(o), callbacks);
}

// The exceptions belong to the package (patchseg.UsageError): the module's
// parent, or the module itself where it is imported alone (as the stub
// generator does, which then lists them in the stubs).
PyObject* new_exception(nb::module_& m, const char* name, const char* doc, PyObject* bases) {
  const std::string module = nb::cast<std::string>(m.attr("__name__"));
  const std::size_t dot = module.rfind('.');
  const std::string package = dot == std::string::npos ? module : module.substr(0, dot);
  PyObject* type = PyErr_NewExceptionWithDoc((package + "." + name).c_str(), doc, bases, nullptr);
  if (type == nullptr) throw nb::python_error();
  m.attr(name) = nb::handle(type);
  return type;
}

void add_exceptions(nb::module_& m) {
  exception_types.error = new_exception(
      m, "Error", "A PatchSeg error; each of its kinds is one of the command line's exit codes.", PyExc_RuntimeError);
  nb::object usage_bases = nb::steal(PyTuple_Pack(2, exception_types.error, PyExc_ValueError));
  exception_types.usage =
      new_exception(m, "UsageError", "An argument or environment variable whose value cannot be used (exit code 2).",
                    usage_bases.ptr());
  exception_types.input =
      new_exception(m, "InputError", "A file (its name in .path) that cannot be read or processed (exit code 3).",
                    exception_types.error);
  exception_types.device =
      new_exception(m, "DeviceError", "An OpenCL device or driver problem (exit code 4).", exception_types.error);
  nb::register_exception_translator(translate_error);
}

}  // namespace
}  // namespace patchseg::python

NB_MODULE(_patchseg, m) {
  namespace nb = nanobind;
  using namespace patchseg;
  using namespace patchseg::python;
  m.doc() = "PatchSeg: body-part segmentation of 3D human meshes (the bindings of the pipeline layer)";
  add_exceptions(m);
  state().settings = tools::read_runtime_settings();
  tools::apply_runtime_settings(state().settings);

  m.def(
      "_set_bundled_data", [](const std::filesystem::path& dir) { state().bundled_data = dir; }, nb::arg("dir"),
      "Where the package's share/ folder is (the bundled model): set by patchseg/__init__.py.");
  m.def("default_model", &default_model,
        "The model used when none is given: $PATCHSEG_MODEL when set, else the bundled one.");

  nb::list names;
  for (int l = kFirstBodyPart; l < kFirstBodyPart + kNumBodyParts; ++l) names.append(body_part_name(l));
  m.attr("part_names") = nb::tuple(names);
  m.def("part_name", &body_part_name, nb::arg("label"), "The name of body-part label 1..8 (\"head\" .. \"foot\").");

  nb::class_<SegmentationResult>(m, "Segmentation",
                                 "The labels of a mesh. Its arrays are read-only views of the result (no copies).")
      .def_prop_ro("vertex_labels", &SegmentationResult::vertex_labels, nb::rv_policy::automatic,
                   "#V int32 body parts 1..8 (0: left unlabelled), per vertex of the input")
      .def_prop_ro("face_labels", &SegmentationResult::face_labels, nb::rv_policy::automatic,
                   "#F int32 body parts 1..8 (0: left unlabelled), per input triangle")
      .def_prop_ro("probabilities", &SegmentationResult::probabilities, nb::rv_policy::automatic,
                   "#V x 8 float32 part probabilities per vertex (after the class prior and the smoothing)")
      .def_prop_ro("vertex_confidence", &SegmentationResult::vertex_confidence, nb::rv_policy::automatic,
                   "#V float32 probability of each vertex's label")
      .def_prop_ro("classified_vertices", &SegmentationResult::classified_vertices,
                   "vertices classified (after any simplification)")
      .def_prop_ro("chunks", &SegmentationResult::chunks, "vertex chunks the grids were made in")
      .def_prop_ro("body", &SegmentationResult::body, "the body classified and what was left out of it (counts)")
      .def_prop_ro("warnings", &SegmentationResult::warnings,
                   "what `patchseg segment` warns of for this mesh (also raised as UserWarning)")
      .def("write", &SegmentationResult::write, nb::arg("out"), nb::arg("picture") = true, nb::arg("image_size") = 512,
           "Writes OUT.ply, the label files OUT.{vertex,face,confidence}.txt and OUT.png, as `patchseg segment -o "
           "OUT.ply` does (out must end in .ply).");

  auto segmenter = nb::class_<ModelSegmenter>(m, "Segmenter",
                                              "A device and models loaded once, for segmenting any number of meshes.");
  segmenter.def(nb::init<const std::optional<PathArgument>&, const std::string&>(), nb::arg("model") = nb::none(),
                nb::arg("device") = "",
                "Loads the models (None: default_model(); several: their probabilities averaged) on the OpenCL "
                "device (index or name substring; \"\": $PATCHSEG_DEVICE, else the first GPU, else the first CPU).");
  segmenter.def_prop_ro("models", &ModelSegmenter::models);
  segmenter.def_prop_ro("classes", &ModelSegmenter::classes);
  def_segment(
      segmenter, "segment",
      [](ModelSegmenter& self, const MeshArgument& mesh, const std::optional<FaceArray>& faces, int max_vertices,
         int smoothing, double prior_exponent, std::string face_vote, int face_smoothing, std::string mirror,
         std::string tie_break, std::size_t max_grid_memory, double min_component_share, bool unlabelled_debris,
         std::optional<nb::callable> progress, std::string name) {
        return self.segment(
            mesh, faces,
            segment_arguments(max_vertices, smoothing, prior_exponent, std::move(face_vote), face_smoothing,
                              std::move(mirror), std::move(tie_break), max_grid_memory, min_component_share,
                              unlabelled_debris, std::move(progress), std::move(name)));
      },
      kSegmentDoc, nb::arg("mesh"), nb::arg("faces") = nb::none(), nb::kw_only());
  def_segment(
      m, "segment",
      [](const MeshArgument& mesh, const std::optional<FaceArray>& faces, const std::optional<PathArgument>& model,
         const std::string& device, int max_vertices, int smoothing, double prior_exponent, std::string face_vote,
         int face_smoothing, std::string mirror, std::string tie_break, std::size_t max_grid_memory,
         double min_component_share, bool unlabelled_debris, std::optional<nb::callable> progress, std::string name) {
        ModelSegmenter segmenter(model, device);
        return segmenter.segment(
            mesh, faces,
            segment_arguments(max_vertices, smoothing, prior_exponent, std::move(face_vote), face_smoothing,
                              std::move(mirror), std::move(tie_break), max_grid_memory, min_component_share,
                              unlabelled_debris, std::move(progress), std::move(name)));
      },
      kSegmentDoc, nb::arg("mesh"), nb::arg("faces") = nb::none(), nb::kw_only(), nb::arg("model") = nb::none(),
      nb::arg("device") = "");

  const ShapeDescriptorOptions descriptor_defaults;
  m.def(
      "features",
      [](const MeshArgument& mesh, const std::optional<FaceArray>& faces, const std::string& set, int eigenpairs,
         int agd_sources, const std::string& normalization, double clip, double curvature_smoothing,
         int curvature_taubin, const std::string& name) {
        ShapeDescriptorOptions options;
        options.feature_set =
            parsed_argument("set", set, [](const std::string& s) { return FeatureSet::parse(s).letters(); });
        options.spectrum.num_eigenpairs = eigenpairs;
        options.agd.num_sources = agd_sources;
        options.normalization.mode = parsed_argument("normalization", normalization, parse_normalization_mode);
        options.normalization.clip_fraction = clip;
        options.curvature.smoothing_length = curvature_smoothing;
        options.curvature.taubin_steps = curvature_taubin;
        const ValidatedMesh validated = mesh_of(mesh, faces, name);
        std::optional<pipeline::MeshFeatures> features;
        {
          nb::gil_scoped_release unlocked;
          features = pipeline::mesh_features(validated, options);
        }
        if (!features->body.counts.complete())
          warn(validated.path,
               "warning: " + pipeline::describe_left_out(features->body.counts, "left without descriptors (NaN rows)"));
        const auto rows = static_cast<std::size_t>(features->rows.rows());
        const auto cols = static_cast<std::size_t>(features->rows.cols());
        return owning_array<float>(std::move(features->rows), rows, cols);
      },
      nb::arg("mesh"), nb::arg("faces") = nb::none(), nb::kw_only(), nb::arg("set") = descriptor_defaults.feature_set,
      nb::arg("eigenpairs") = descriptor_defaults.spectrum.num_eigenpairs,
      nb::arg("agd_sources") = descriptor_defaults.agd.num_sources, nb::arg("normalization") = "minmax",
      nb::arg("clip") = descriptor_defaults.normalization.clip_fraction,
      nb::arg("curvature_smoothing") = descriptor_defaults.curvature.smoothing_length,
      nb::arg("curvature_taubin") = descriptor_defaults.curvature.taubin_steps, nb::arg("name") = kArrayMeshName,
      "The per-vertex shape descriptors of `patchseg features`: #V x C float32 (feature_channels(set) names the "
      "columns), each kind normalized to [0, 1]; NaN rows for debris and vertices in no face.");
  m.def(
      "feature_channels",
      [](const std::string& set) {
        return descriptor_channel_names(
            parsed_argument("set", set, [](const std::string& s) { return FeatureSet::parse(s); }));
      },
      nb::arg("set") = descriptor_defaults.feature_set, "The column names of features(..., set=set).");

  m.def(
      "geodesic",
      [](const MeshArgument& mesh, const std::optional<FaceArray>& faces, int source, double radius,
         const std::string& name) {
        const ValidatedMesh validated = mesh_of(mesh, faces, name);
        GeodesicOptions options;
        options.max_distance = radius;
        std::optional<GeodesicResult> result;
        {
          nb::gil_scoped_release unlocked;
          result = pipeline::mesh_geodesic(validated, source, options);
        }
        const std::size_t n = result->distance.size();
        return owning_array<double>(std::move(result->distance.values()), n);
      },
      nb::arg("mesh"), nb::arg("faces") = nb::none(), nb::arg("source") = 0,
      nb::arg("radius") = std::numeric_limits<double>::infinity(), nb::kw_only(), nb::arg("name") = kArrayMeshName,
      "Exact (ICH) geodesic distances from vertex `source`, as `patchseg geodesic`: #V float64 in mesh units, "
      "inf past `radius` or where not reached.");

  m.def(
      "read_mesh",
      [](const std::filesystem::path& path) {
        std::optional<ValidatedMesh> mesh;
        {
          nb::gil_scoped_release unlocked;
          mesh = load_mesh(path.string());
        }
        TriangleMesh& input = mesh->input;
        const auto nv = static_cast<std::size_t>(input.num_vertices());
        const auto nf = static_cast<std::size_t>(input.num_faces());
        return nb::make_tuple(owning_array<double>(std::move(input.vertices), nv, 3),
                              owning_array<int>(std::move(input.faces), nf, 3));
      },
      nb::arg("path"),
      "(V, F) of a mesh file (OBJ, OFF, PLY, STL): #V x 3 float64 positions and #F x 3 int32 triangles in file "
      "order (polygons fan-split), after validation (InputError for a fatal problem).");
  m.def(
      "write_mesh",
      [](const std::filesystem::path& path, const VertexArray& vertices, const FaceArray& faces,
         const std::optional<ElementArray<int>>& vertex_labels, const std::optional<ElementArray<int>>& face_labels,
         const std::optional<ElementArray<float>>& vertex_confidence) {
        const ValidatedMesh mesh = mesh_of_arrays(vertices, faces, path.string());
        MeshAttributes attributes;
        if (vertex_labels) attributes.vertex_labels = VertexData<int>(values_of(*vertex_labels));
        if (face_labels) attributes.face_labels = FaceData<int>(values_of(*face_labels));
        if (vertex_confidence) attributes.vertex_confidence = VertexData<float>(values_of(*vertex_confidence));
        nb::gil_scoped_release unlocked;
        write_mesh(path.string(), mesh.input, attributes);
      },
      nb::arg("path"), nb::arg("vertices"), nb::arg("faces"), nb::kw_only(), nb::arg("vertex_labels") = nb::none(),
      nb::arg("face_labels") = nb::none(), nb::arg("vertex_confidence") = nb::none(),
      "Writes a mesh atomically, the format by the extension: .ply (ASCII, with the labels and confidences "
      "given as properties), .obj or .off (geometry only).");

  nb::class_<nn::TrainingProgress>(m, "TrainingProgress", "A training run's progress report")
      .def_ro("epoch", &nn::TrainingProgress::epoch, "0-based")
      .def_ro("epochs", &nn::TrainingProgress::epochs)
      .def_ro("batch", &nn::TrainingProgress::batch, "batches done in this epoch")
      .def_ro("batches", &nn::TrainingProgress::batches, "batches in this epoch")
      .def_ro("learning_rate", &nn::TrainingProgress::learning_rate)
      .def_ro("loss", &nn::TrainingProgress::loss, "mean training loss of the epoch so far")
      .def_ro("accuracy", &nn::TrainingProgress::accuracy, "training accuracy of the epoch so far")
      .def_ro("samples_per_second", &nn::TrainingProgress::samples_per_second)
      .def_ro("eta_seconds", &nn::TrainingProgress::eta_seconds, "to the end of the run at this speed")
      .def("__repr__", &nn::format_progress);
  nb::class_<pipeline::TrainingRunResult>(m, "TrainingResult", "What a training run ended with")
      .def_ro("epochs", &pipeline::TrainingRunResult::epochs)
      .def_ro("validated", &pipeline::TrainingRunResult::validated, "the run had validation meshes")
      .def_ro("best_epoch", &pipeline::TrainingRunResult::best_epoch, "0-based epoch of model.psm")
      .def_ro("best_accuracy", &pipeline::TrainingRunResult::best_accuracy, "its validation accuracy (validated runs)")
      .def_ro("model_path", &pipeline::TrainingRunResult::model_path);

  const pipeline::TrainingRunOptions t;
  m.def("train", &train, nb::arg("cache"), nb::arg("out"), nb::kw_only(), nb::arg("init") = nb::none(),
        nb::arg("recipe") = t.recipe, nb::arg("schedule") = t.schedule, nb::arg("width") = t.width,
        nb::arg("epochs") = t.epochs, nb::arg("samples_per_class") = t.samples_per_class,
        nb::arg("lr_start") = t.lr_start, nb::arg("lr_end") = t.lr_end, nb::arg("batch") = t.batch,
        nb::arg("batch_norm") = t.batch_norm, nb::arg("dropout") = t.dropout,
        nb::arg("validation_fraction") = t.validation_fraction, nb::arg("validation_offset") = t.validation_offset,
        nb::arg("validation_samples") = t.validation_samples, nb::arg("mirror") = t.mirror, nb::arg("seed") = t.seed,
        nb::arg("resume") = t.resume, nb::arg("device") = "", nb::arg("progress_every") = t.progress_every,
        nb::arg("progress") = nb::none(), nb::arg("on_message") = nb::none(), nb::arg("arch") = t.arch,
        "Trains (or, with resume, continues) a run in folder `out` on preprocess caches, as `patchseg train` "
        "(pipeline/training_run.hpp): 0 (-1 for samples_per_class) takes the recipe's value; progress(report) "
        "is called every progress_every batches with a TrainingProgress, on_message(line) with what the run "
        "says. With resume, give the options the run was started with.");
}
