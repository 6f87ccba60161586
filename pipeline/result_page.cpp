#include "pipeline/result_page.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/file_context.hpp"
#include "host/dataset/body_part_label.hpp"
#include "host/dataset/dataset_index.hpp"
#include "host/dataset/label_file.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "host/eval/prediction_file.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_reader.hpp"
#include "host/render/colormap.hpp"
#include "host/render/mesh_renderer.hpp"
#include "pipeline/page_templates.hpp"
#include "pipeline/segmentation_files.hpp"

namespace patchseg::pipeline {
namespace fs = std::filesystem;
namespace {

static_assert(std::endian::native == std::endian::little, "the page's arrays are the memory's little-endian bytes");

constexpr int kConfidenceColors = 64;  // samples of the colour map; the page interpolates between them

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t word = 0;
    for (std::size_t k = 0; k < 3; ++k) word = (word << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(word >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

template <typename T>
std::string base64_of(const std::vector<T>& values) {
  return base64(std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T)));
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The mean of the IoUs that are defined (classes true or predicted somewhere).
double mean_defined(const ClassVector& iou) {
  double sum = 0.0;
  int defined = 0;
  for (const double x : iou)
    if (!std::isnan(x)) {
      sum += x;
      ++defined;
    }
  return defined > 0 ? sum / defined : std::nan("");
}

nlohmann::json iou_json(const ClassVector& iou) {
  nlohmann::json out = nlohmann::json::array();
  for (const double x : iou) out.push_back(finite_or_null(x));
  return out;
}

// The legend's entries: the body parts, then unlabelled.
std::vector<int> legend_labels() {
  std::vector<int> labels;
  for (int l = kFirstBodyPart; l < kFirstBodyPart + kNumBodyParts; ++l) labels.push_back(l);
  labels.push_back(kUnlabelled);
  return labels;
}

std::string read_script(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path.string(),
                     "three.js not found (install Debian's libjs-three, as scripts/setup.sh does, or point the "
                     "page at a folder holding build/three.min.js and examples/js/controls/OrbitControls.js)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<fs::path> script_paths(const ResultPageOptions& options) {
  const fs::path dir(options.three_js_dir);
  return {dir / "build" / "three.min.js", dir / "examples" / "js" / "controls" / "OrbitControls.js"};
}

// Text safe inside an HTML script element: no "</" that could close it.
std::string inline_script(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3))
    text.replace(at, 2, "<\\/");
  return text;
}

std::string html_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Ground truth for the results: a dataset's entries by name, or a label file
// beside each input.
class TruthSource {
 public:
  explicit TruthSource(const ResultPageOptions& options) : options_(options) {
    transfer_.allow_unlabelled = true;  // debris of a perturbed copy: scored nowhere, as by evaluate
    transfer_.vertex_rule = parse_vertex_label_rule(options.vertex_rule);
    if (options.dataset.empty()) return;
    DatasetIndexOptions index_options;
    if (options.layout != "auto") index_options.layout = parse_dataset_layout(options.layout);
    index_options.generic_label_kind = parse_label_kind(options.labels);
    const DatasetIndex index = index_dataset(options.dataset, index_options);
    for (const DatasetEntry& entry : index.entries) {
      if (options.split != "all" && entry.split != parse_split(options.split)) continue;
      by_name_[entry.name].push_back(entry);
      by_stem_[fs::path(entry.mesh_path).stem().string()].push_back(entry);
    }
  }

  // The entry to score `result` against, or nullopt with the reason in `why`.
  std::optional<DatasetEntry> entry_for(const SegmentResult& result, std::string& why) const {
    if (!options_.dataset.empty()) {
      for (const auto* table : {&by_name_, &by_stem_}) {
        const auto found = table->find(result.name);
        if (found == table->end()) continue;
        if (found->second.size() > 1)
          throw InputError(options_.dataset, "has " + std::to_string(found->second.size()) + " meshes named " +
                                                 result.name + " (choose a split)");
        return found->second.front();
      }
      why = "no mesh of that name in " + options_.dataset;
      return std::nullopt;
    }
    if (!options_.truth_beside_inputs || result.input.empty()) return std::nullopt;
    const auto labels = find_labels_beside(result.input);
    if (!labels) return std::nullopt;
    // A segment run writing beside its input leaves its own label files there.
    for (const char* own : {".face.txt", ".vertex.txt"}) {
      std::error_code ec;
      if (fs::equivalent(labels->path, companion_path(result.path, own), ec)) return std::nullopt;
    }
    DatasetEntry entry;
    entry.name = result.name;
    entry.mesh_path = result.input;
    entry.labels = *labels;
    return entry;
  }

  const LabelTransferOptions& transfer() const { return transfer_; }
  // Without a dataset, ground truth is a guess from file names: a file that
  // does not fit is noted, not fatal.
  bool explicit_truth() const { return !options_.dataset.empty(); }

 private:
  const ResultPageOptions& options_;
  LabelTransferOptions transfer_;
  std::map<std::string, std::vector<DatasetEntry>> by_name_, by_stem_;
};

nlohmann::json score_json(const MeshScore& score, const std::string& truth) {
  return {{"truth", truth},
          {"area_accuracy", score.area_accuracy},
          {"face_accuracy", score.face_accuracy},
          {"vertex_accuracy", score.vertex_accuracy ? nlohmann::json(*score.vertex_accuracy) : nlohmann::json(nullptr)},
          {"iou", iou_json(score.iou)},
          {"mean_iou", finite_or_null(mean_defined(score.iou))}};
}

// The page's record of one mesh (the layout in result_page.hpp).
nlohmann::json mesh_json(const SegmentResult& r) {
  const int nv = r.mesh.num_vertices();
  const int nf = r.mesh.num_faces();
  if (r.face_labels.size() != static_cast<std::size_t>(nf) ||
      r.vertex_confidence.size() != static_cast<std::size_t>(nv))
    throw Error(r.path + ": " + std::to_string(r.face_labels.size()) + " face labels and " +
                std::to_string(r.vertex_confidence.size()) + " confidences for " + std::to_string(nf) + " faces and " +
                std::to_string(nv) + " vertices");
  // In the unit frame the floats neither overflow nor lose the shape, whatever the file's unit.
  std::vector<int> all(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v) all[static_cast<std::size_t>(v)] = v;
  const UnitFrame frame = unit_frame(r.mesh.vertices, all);
  TriangleMesh unit;
  unit.vertices.resize(nv, 3);
  unit.faces = r.mesh.faces;
  std::vector<float> positions;
  positions.reserve(3 * static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v) {
    unit.vertices.row(v) = frame.to_unit(r.mesh.vertex(v)).transpose();
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(unit.vertices(v, k)));
  }
  std::string indices;
  const int index_bytes = nv <= 65536 ? 2 : 4;
  if (index_bytes == 2) {
    std::vector<std::uint16_t> small(r.mesh.faces.data(), r.mesh.faces.data() + r.mesh.faces.size());
    indices = base64_of(small);
  } else {
    std::vector<std::uint32_t> large(r.mesh.faces.data(), r.mesh.faces.data() + r.mesh.faces.size());
    indices = base64_of(large);
  }
  std::vector<std::uint8_t> labels(r.face_labels.begin(), r.face_labels.end());

  const FaceData<double> area = face_areas(unit);
  std::map<int, double> area_of;
  double total = 0.0;
  for (int f = 0; f < nf; ++f) {
    area_of[r.face_labels[f]] += area[f];
    total += area[f];
  }
  nlohmann::json shares = nlohmann::json::array();
  for (const int label : legend_labels()) shares.push_back(total > 0.0 ? area_of[label] / total : 0.0);

  const MeshView view = upright_front_view(unit);
  return {{"name", r.name},
          {"path", r.path},
          {"vertices", nv},
          {"faces", nf},
          {"positions", base64_of(positions)},
          {"indices", indices},
          {"index_bytes", index_bytes},
          {"face_labels", base64_of(labels)},
          {"confidence", base64_of(r.vertex_confidence.values())},
          {"area_share", shares},
          {"view",
           {{"direction", {view.direction.x(), view.direction.y(), view.direction.z()}},
            {"up", {view.up.x(), view.up.y(), view.up.z()}}}},
          {"score", nullptr}};
}

std::vector<int> checked_labels(const std::string& path, std::size_t count, const std::string& element) {
  std::vector<int> labels = read_label_file(path, true);
  if (labels.size() != count)
    throw InputError(
        path, std::to_string(labels.size()) + " labels, but the mesh has " + std::to_string(count) + " " + element);
  return labels;
}

SegmentResult read_segment_result(const std::string& ply) {
  const ValidatedMesh mesh = load_mesh(ply);
  SegmentResult r;
  r.name = fs::path(ply).stem().string();
  r.path = ply;
  r.mesh = mesh.input;
  const auto nv = static_cast<std::size_t>(mesh.input.num_vertices());
  const auto nf = static_cast<std::size_t>(mesh.input.num_faces());
  r.face_labels = FaceData<int>(checked_labels(companion_path(ply, ".face.txt"), nf, "faces"));
  r.vertex_labels = VertexData<int>(checked_labels(companion_path(ply, ".vertex.txt"), nv, "vertices"));
  const std::string confidence_path = companion_path(ply, ".confidence.txt");
  const std::vector<double> confidence = read_confidence_file(confidence_path);
  if (confidence.size() != nv)
    throw InputError(confidence_path, std::to_string(confidence.size()) + " confidences, but the mesh has " +
                                          std::to_string(nv) + " vertices");
  r.vertex_confidence = VertexData<float>(std::vector<float>(confidence.begin(), confidence.end()));
  return r;
}

// File system questions answered false on an error (a folder that cannot be read) rather than thrown.
bool exists_quietly(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

bool regular_file_quietly(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

// summary.json of a folder of results: its top-level facts, and the inputs
// of the results it names (the layout is the batch's; only this is relied on).
void read_summary(const fs::path& file, SegmentResultSet& set, std::size_t first_result) {
  std::ifstream in(file);
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    throw InputError(file.string(), "not valid JSON");
  }
  if (summary.is_object()) {
    for (const auto& [key, value] : summary.items()) {
      if (value.is_string())
        set.run.emplace_back(key, value.get<std::string>());
      else if (value.is_number() || value.is_boolean())
        set.run.emplace_back(key, value.dump());
    }
  }
  const fs::path folder = file.parent_path();
  const auto as_path = [&](const std::string& text) {
    const fs::path p(text);
    return p.is_absolute() || exists_quietly(p) ? p : folder / p;
  };
  const std::function<void(const nlohmann::json&)> visit = [&](const nlohmann::json& node) {
    if (node.is_object()) {
      std::vector<fs::path> strings;
      for (const auto& item : node.items())
        if (item.value().is_string()) strings.push_back(as_path(item.value().get<std::string>()));
      for (std::size_t i = first_result; i < set.results.size(); ++i) {
        SegmentResult& r = set.results[i];
        if (!std::any_of(strings.begin(), strings.end(), [&](const fs::path& p) { return same_file(p, r.path); }))
          continue;
        for (const fs::path& p : strings) {
          if (is_mesh_file(p.string()) && regular_file_quietly(p) && !same_file(p, r.path)) r.input = p.string();
        }
      }
    }
    if (node.is_structured())
      for (const auto& child : node) visit(child);
  };
  visit(summary);
}

void read_folder(const fs::path& folder, SegmentResultSet& set) {
  const std::size_t first = set.results.size();
  std::vector<fs::path> plys;
  std::error_code ec;
  for (fs::directory_iterator item(folder, ec), end; !ec && item != end; item.increment(ec))
    if (item->path().extension() == ".ply" && regular_file_quietly(item->path())) plys.push_back(item->path());
  if (ec) throw InputError(folder.string(), "cannot list the folder: " + ec.message());
  std::sort(plys.begin(), plys.end());
  for (const fs::path& ply : plys) {
    if (exists_quietly(companion_path(ply.string(), ".face.txt")))
      set.results.push_back(read_segment_result(ply.string()));
    else
      set.notes.push_back(ply.string() + ": no " +
                          fs::path(companion_path(ply.string(), ".face.txt")).filename().string() +
                          " beside it, so no segment output; left out");
  }
  if (set.results.size() == first)
    throw InputError(folder.string(), "holds no segment output (OUT.ply with OUT.face.txt beside it)");
  if (exists_quietly(folder / "summary.json")) read_summary(folder / "summary.json", set, first);
}

}  // namespace

SegmentResult segment_result(const std::string& input, const std::string& out, const ValidatedMesh& mesh,
                             const Segmentation& s) {
  SegmentResult r;
  r.name = fs::path(out).stem().string();
  r.path = out;
  r.input = input;
  r.mesh = mesh.input;
  r.face_labels = s.face_labels;
  r.vertex_labels = s.vertex_labels;
  r.vertex_confidence = s.vertex_confidence;
  return r;
}

SegmentResultSet read_segment_results(const std::vector<std::string>& paths) {
  SegmentResultSet set;
  for (const std::string& path : paths) {
    std::error_code ec;
    if (fs::is_directory(path, ec))
      read_folder(path, set);
    else if (fs::path(path).extension() == ".ply")
      set.results.push_back(read_segment_result(path));
    else if (!fs::exists(path, ec))
      throw InputError(path, "no such file or folder");
    else
      throw InputError(path, "not a segment output (a .ply written by patchseg segment) nor a folder of them");
  }
  std::stable_sort(set.results.begin(), set.results.end(),
                   [](const SegmentResult& a, const SegmentResult& b) { return a.name < b.name; });
  return set;
}

void check_result_page_scripts(const ResultPageOptions& options) {
  for (const fs::path& path : script_paths(options))
    if (!regular_file_quietly(path)) read_script(path);  // throws, naming the file
}

ResultPage build_result_page(const std::vector<SegmentResult>& results, const ResultPageOptions& options) {
  if (results.empty()) throw Error("a result page needs at least one result");
  const std::vector<fs::path> scripts = script_paths(options);
  const std::string three = read_script(scripts[0]);
  const std::string orbit_controls = read_script(scripts[1]);

  ResultPage page;
  const TruthSource truth(options);
  nlohmann::json meshes = nlohmann::json::array();
  std::vector<MeshScore> scores;
  for (const SegmentResult& r : results) {
    nlohmann::json mesh = mesh_json(r);
    std::string why;
    if (const auto entry = truth.entry_for(r, why)) {
      try {
        const LabeledMesh labeled = load_labeled_mesh(*entry, truth.transfer());
        MeshPrediction prediction;
        prediction.vertex_labels = r.vertex_labels;
        prediction.face_labels = r.face_labels;
        MeshScore score = score_prediction(labeled, prediction);
        score.name = r.name;
        mesh["score"] = score_json(score, entry->labels.path);
        scores.push_back(score);
      } catch (const InputError& e) {
        if (truth.explicit_truth()) throw;
        why = std::string("ground truth beside the input not read: ") + e.what();
      } catch (const Error& e) {
        why = "not scored against " + entry->labels.path + ": " + e.what();
      }
    }
    if (!why.empty()) page.notes.push_back(r.name + ": " + why);
    meshes.push_back(std::move(mesh));
  }
  if (truth.explicit_truth() && scores.empty())
    throw InputError(options.dataset, "has no mesh of a result's name (" + results.front().name + ", ...)");

  nlohmann::json summary = nullptr;
  if (!scores.empty()) {
    page.summary = summarize_scores(scores);
    const DatasetScore& s = *page.summary;
    summary = {
        {"meshes", s.num_meshes},
        {"area_accuracy", s.mean_area_accuracy},
        {"face_accuracy", s.mean_face_accuracy},
        {"vertex_accuracy", s.mean_vertex_accuracy ? nlohmann::json(*s.mean_vertex_accuracy) : nlohmann::json(nullptr)},
        {"iou", iou_json(s.iou)},
        {"mean_iou", finite_or_null(s.mean_iou)}};
  }
  nlohmann::json parts = nlohmann::json::array();
  for (const int label : legend_labels()) {
    const auto c = body_part_color(label);
    parts.push_back({{"label", label},
                     {"name", label == kUnlabelled ? "unlabelled" : body_part_name(label)},
                     {"color", {c[0], c[1], c[2]}}});
  }
  nlohmann::json colors = nlohmann::json::array();
  for (int i = 0; i < kConfidenceColors; ++i) {
    const Rgb c = viridis(static_cast<double>(i) / (kConfidenceColors - 1));
    colors.push_back({c[0], c[1], c[2]});
  }
  nlohmann::json run = nlohmann::json::array();
  for (const auto& [key, value] : options.run) run.push_back({key, value});
  const nlohmann::json data = {{"parts", parts},   {"confidence_colors", colors}, {"run", run},
                               {"meshes", meshes}, {"summary", summary},          {"notes", page.notes}};

  const auto& templates = page_templates();
  const auto found = templates.find("result_page.html");
  if (found == templates.end()) throw Error("the result page template is not embedded");
  page.html = found->second;
  // Placeholders filled in the template's order, each once, so that no
  // inserted text is searched for the next one.
  const std::string head = html_escaped(options.title);
  // A file name that is not UTF-8 shows U+FFFD in the page rather than failing it.
  const std::string json = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::size_t from = 0;
  for (const auto& [placeholder, value] :
       std::vector<std::pair<std::string, std::string>>{{"@@TITLE@@", head},
                                                        {"@@THREE_JS@@", inline_script(three)},
                                                        {"@@ORBIT_CONTROLS_JS@@", inline_script(orbit_controls)},
                                                        {"@@TITLE@@", head},
                                                        {"@@DATA@@", inline_script(json)}}) {
    const std::size_t at = page.html.find(placeholder, from);
    if (at == std::string::npos) throw Error("the result page template lacks " + placeholder);
    page.html.replace(at, placeholder.size(), value);
    from = at + value.size();
  }
  page.meshes = static_cast<int>(results.size());
  return page;
}

ResultPage write_result_page(const std::string& out, const std::vector<SegmentResult>& results,
                             const ResultPageOptions& options) {
  ResultPage page = build_result_page(results, options);
  write_file_atomically(out, [&](std::ostream& o) { o << page.html; });
  return page;
}

}  // namespace patchseg::pipeline
