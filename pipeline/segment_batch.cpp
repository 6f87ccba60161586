#include "pipeline/segment_batch.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "host/cl/device_context.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/core/file_context.hpp"
#include "host/core/stage_timings.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_reader.hpp"
#include "pipeline/result_page.hpp"

namespace patchseg::pipeline {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The faces and the share of the surface area of each part.
void count_parts(const TriangleMesh& mesh, const FaceData<int>& labels, MeshSegmentationReport& report) {
  const FaceData<double> areas = face_areas(mesh);
  double total = 0;
  std::array<double, kNumBodyParts> part_area{};
  double unlabelled = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    total += areas[f];
    if (is_body_part_label(labels[f])) {
      ++report.part_faces[body_part_slot(labels[f])];
      part_area[body_part_slot(labels[f])] += areas[f];
    } else {
      unlabelled += areas[f];
    }
  }
  if (!(total > 0)) return;
  for (std::size_t p = 0; p < part_area.size(); ++p) report.part_area_share[p] = part_area[p] / total;
  report.unlabelled_area_share = unlabelled / total;
}

// A folder's mesh files, subfolders included, in name order.
std::vector<fs::path> mesh_files_in(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(folder, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file(ec) && is_mesh_file(it->path().string())) files.push_back(it->path());
  }
  if (ec) throw InputError(folder.string(), "cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

// Keys in the order the header documents (ordered_json keeps insertion order).
nlohmann::ordered_json to_json(const MeshSegmentationReport& r) {
  nlohmann::ordered_json j = {
      {"path", r.path}, {"output", r.output}, {"status", r.segmented() ? "segmented" : "failed"}};
  if (!r.segmented()) j["error"] = r.error;
  j["vertices"] = r.vertices;
  j["faces"] = r.faces;
  j["seconds"] = r.seconds;
  if (r.segmented()) {
    nlohmann::ordered_json shares = nlohmann::ordered_json::object();
    for (int l = kFirstBodyPart; l < kFirstBodyPart + kNumBodyParts; ++l)
      shares[body_part_name(l)] = r.part_area_share[body_part_slot(l)];
    if (r.unlabelled_area_share > 0) shares["unlabelled"] = r.unlabelled_area_share;
    j["area_share"] = shares;
  }
  return j;
}

void write_summary(const SegmentBatch& batch, const std::vector<std::string>& models, int meshes) {
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const MeshSegmentationReport& r : batch.meshes) results.push_back(to_json(r));
  const nlohmann::ordered_json summary = {{"models", models},
                                          {"meshes", meshes},
                                          {"failed", batch.failed},
                                          {"seconds", batch.seconds},
                                          {"results", results}};
  write_file_atomically(batch.summary_path, [&](std::ostream& out) { out << summary.dump(2) << "\n"; });
}

}  // namespace

MeshSegmentationReport segment_mesh(Segmenter& segmenter, const ValidatedMesh& mesh, const std::string& out,
                                    const SegmentOptions& options, const SegmentationFileOptions& files,
                                    const std::function<void(const std::string&)>& on_warning) {
  const auto start = std::chrono::steady_clock::now();
  MeshSegmentationReport report;
  report.path = mesh.path;
  report.output = out;
  report.vertices = mesh.input.num_vertices();
  report.faces = mesh.input.num_faces();
  const Segmentation s = segmenter.segment(mesh, options);
  const std::string warning = body_warning(s.body, options.label_left_out);
  if (on_warning && !warning.empty()) on_warning(mesh.path + ": " + warning);
  StageTimer writing(options.timings, Stage::kWrite);
  write_segmentation_files(out, mesh, s, files);
  if (files.page) write_result_page(companion_path(out, ".html"), {segment_result(mesh.path, out, mesh, s)});
  writing.stop();
  report.body_vertices = s.body.vertices;
  report.classified_vertices = s.classified_vertices;
  report.chunks = s.chunks;
  count_parts(mesh.input, s.face_labels, report);
  report.seconds = seconds_since(start);
  return report;
}

std::vector<std::pair<std::string, std::string>> batch_outputs(const std::vector<std::string>& inputs,
                                                               const std::string& out_dir) {
  struct Found {
    fs::path mesh, name;  // name: the output's path under out_dir, without extension
  };
  std::vector<Found> found;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      const std::vector<fs::path> files = mesh_files_in(input);
      if (files.empty()) throw InputError(input, "holds no mesh file (.obj .off .ply .stl)");
      // Lexically, not fs::relative: that follows links, and a linked mesh
      // would put its outputs beside the link's target, outside out_dir.
      for (const fs::path& file : files) found.push_back({file, file.lexically_relative(input).replace_extension()});
    } else if (fs::exists(input, ec)) {
      if (!is_mesh_file(input)) throw InputError(input, "not a mesh file segment reads (.obj .off .ply .stl)");
      found.push_back({input, fs::path(input).stem()});
    } else {
      throw InputError(input, "no such file or folder");
    }
  }
  std::map<fs::path, int> uses;
  for (const Found& f : found) ++uses[f.name];
  std::vector<std::pair<std::string, std::string>> outputs;
  std::map<fs::path, int> taken;
  for (const Found& f : found) {
    fs::path name = f.name;
    if (uses[name] > 1) name += "_" + f.mesh.extension().string().substr(1);
    // The same file given twice, or the same path inside two folders: numbered.
    if (const int n = taken[name]++; n > 0) name += "_" + std::to_string(n + 1);
    outputs.emplace_back(f.mesh.string(), (fs::path(out_dir) / name).string() + ".ply");
  }
  return outputs;
}

SegmentBatch segment_batch(const SegmentBatchOptions& options, const SegmentBatchCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  SegmentBatch batch;
  batch.summary_path = (fs::path(options.out_dir) / "summary.json").string();
  const std::vector<std::pair<std::string, std::string>> jobs = batch_outputs(options.inputs, options.out_dir);
  for (const auto& job : jobs) check_segmentation_output(job.second);
  check_model_files(options.models);
  StageTimer setup(options.segment.timings, Stage::kSetup);
  cl::DeviceContext context = cl::DeviceContext::from_options(options.device);
  Segmenter segmenter(context, options.models);
  setup.stop();
  const int meshes = static_cast<int>(jobs.size());
  if (callbacks.on_start) callbacks.on_start(meshes);
  for (const auto& job : jobs) {
    // Named references, not a structured binding: clang 14 (the fuzz build)
    // cannot capture a binding in the lambda below.
    const std::string& path = job.first;
    const std::string& out = job.second;
    const auto mesh_start = std::chrono::steady_clock::now();
    MeshSegmentationReport report;
    std::exception_ptr device_failure;
    try {
      report = naming_file(path, [&] {
        StageTimer reading(options.segment.timings, Stage::kRead);
        const ValidatedMesh mesh = load_mesh(path);
        reading.stop();
        if (callbacks.on_warning)
          for (const std::string& line : mesh_warnings(mesh)) callbacks.on_warning(mesh.path + ": " + line);
        return segment_mesh(segmenter, mesh, out, options.segment, options.files, callbacks.on_warning);
      });
    } catch (const InputError& e) {
      report.error = e.what();
    } catch (const DeviceError& e) {
      report.error = e.what();
      device_failure = std::current_exception();
    }
    report.path = path;
    report.output = out;
    if (!report.segmented()) {
      report.seconds = seconds_since(mesh_start);
      ++batch.failed;
    }
    batch.meshes.push_back(report);
    batch.seconds = seconds_since(start);
    write_summary(batch, options.models, meshes);
    if (device_failure) std::rethrow_exception(device_failure);
    if (callbacks.on_mesh) callbacks.on_mesh(batch.meshes.back());
  }
  return batch;
}

}  // namespace patchseg::pipeline
