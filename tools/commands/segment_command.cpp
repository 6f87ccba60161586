// patchseg segment MESH -o OUT.ply [--model FILE]: body-part labels of any
// supported mesh file, written as OUT.ply, the label files and OUT.png
// (pipeline/segmentation_files.hpp). patchseg segment MESH|FOLDER... --out-dir
// DIR: every mesh, the model loaded once, with DIR/summary.json
// (pipeline/segment_batch.hpp).

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>

#include "host/cl/device_context.hpp"
#include "host/core/error.hpp"
#include "host/core/file_context.hpp"
#include "host/core/progress_meter.hpp"
#include "host/core/stage_timings.hpp"
#include "host/dataset/body_part_label.hpp"
#include "pipeline/result_page.hpp"
#include "pipeline/segment_batch.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/segment_options.hpp"

namespace patchseg::tools {
namespace {

struct SegmentArgs {
  std::vector<std::string> meshes, models;
  std::string out, out_dir, device, tie_break = "random";
  std::size_t max_grid_mb = 1024;
  pipeline::SegmentOptions classification;
  pipeline::SegmentationFileOptions files;
  bool no_png = false;
  bool html = false;
  bool timings = false;

  pipeline::SegmentOptions segment_options() const {
    pipeline::SegmentOptions options = classification;
    options.max_grid_bytes = max_grid_mb << 20;
    options.vote.tie_break = parse_vote_tie_break(tie_break);
    return options;
  }
  pipeline::SegmentationFileOptions file_options() const {
    pipeline::SegmentationFileOptions options = files;
    options.picture = !no_png;
    options.page = html;
    return options;
  }
};

void print_warning(const std::string& line) { std::cerr << "patchseg: " << line << "\n"; }

// --model, else $PATCHSEG_MODEL or the bundled model.
std::vector<std::string> models_of(const SegmentArgs& a, const RuntimeSettings& settings) {
  return a.models.empty() ? std::vector{default_model_path(settings)} : a.models;
}

void run_segment(const SegmentArgs& a, const RuntimeSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string& path = a.meshes.front();
  pipeline::check_segmentation_output(a.out);
  if (a.html) pipeline::check_result_page_scripts({});
  StageTimings timings;
  StageTimings* const timed = a.timings ? &timings : nullptr;
  StageTimer stage(timed, Stage::kRead);
  const ValidatedMesh mesh = load_mesh(path);
  for (const std::string& line : pipeline::mesh_warnings(mesh)) print_warning(path + ": " + line);
  const std::vector<std::string> models = models_of(a, settings);
  pipeline::check_model_files(models);
  stage.next(Stage::kSetup);
  cl::DeviceContext context = cl::DeviceContext::from_options(settings.device_options(a.device));
  pipeline::Segmenter segmenter(context, models);
  stage.stop();

  pipeline::SegmentOptions options = a.segment_options();
  options.timings = timed;
  options.on_progress = [](int done, int total) {
    std::cerr << "segment: " << done << "/" << total << " grids classified\n";
  };
  const pipeline::MeshSegmentationReport r =
      pipeline::segment_mesh(segmenter, mesh, a.out, options, a.file_options(), print_warning);

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (timed) std::cerr << format_stage_timings(timings, seconds, "segment timings of " + path);
  std::cout << "segmented " << path << ": " << r.vertices << " vertices, " << r.faces << " faces in " << std::fixed
            << std::setprecision(1) << seconds << " s ("
            << (r.classified_vertices < r.body_vertices
                    ? "classified on a simplification to " + std::to_string(r.classified_vertices) + " vertices, "
                    : "")
            << r.chunks << (r.chunks == 1 ? " chunk" : " chunks") << (models.size() == 1 ? ", model" : ", models");
  for (const std::string& model : models) std::cout << " " << model;
  std::cout << ")\nfaces per part:";
  for (int l = kFirstBodyPart; l < kFirstBodyPart + kNumBodyParts; ++l)
    std::cout << " " << body_part_name(l) << " " << r.part_faces[body_part_slot(l)] << ";";
  std::cout << "\nwrote " << a.out << (a.no_png ? "" : ", " + pipeline::companion_path(a.out, ".png"))
            << (a.html ? ", " + pipeline::companion_path(a.out, ".html") : "") << " and the label files "
            << pipeline::companion_path(a.out, ".{vertex,face,confidence}.txt") << "\n";
}

void run_batch(const SegmentArgs& a, const RuntimeSettings& settings) {
  if (a.html) pipeline::check_result_page_scripts({});
  const std::vector<std::string> models = models_of(a, settings);
  pipeline::SegmentBatchOptions options;
  options.inputs = a.meshes;
  options.out_dir = a.out_dir;
  options.models = models;
  options.device = settings.device_options(a.device);
  options.segment = a.segment_options();
  options.files = a.file_options();
  StageTimings timings;
  if (a.timings) options.segment.timings = &timings;
  std::unique_ptr<ProgressMeter> progress;
  pipeline::SegmentBatchCallbacks callbacks;
  callbacks.on_start = [&](int meshes) { progress = std::make_unique<ProgressMeter>("segment", meshes, std::cerr); };
  // A line of its own below the progress line (redrawn in place on a terminal).
  callbacks.on_warning = [](const std::string& line) { std::cerr << "\npatchseg: " << line << "\n"; };
  callbacks.on_mesh = [&](const pipeline::MeshSegmentationReport& r) {
    if (!r.segmented()) std::cerr << "\npatchseg: error: " << r.error << "\n";
    progress->step(r.path);
  };
  const pipeline::SegmentBatch batch = pipeline::segment_batch(options, callbacks);
  progress->finish();
  if (a.timings) std::cerr << format_stage_timings(timings, batch.seconds, "segment timings, summed over the meshes");
  const int meshes = static_cast<int>(batch.meshes.size());
  std::cout << "segmented " << meshes - batch.failed << " of " << meshes << " meshes in " << std::fixed
            << std::setprecision(1) << batch.seconds << " s (" << (models.size() == 1 ? "model" : "models");
  for (const std::string& model : models) std::cout << " " << model;
  std::cout << "); outputs in " << a.out_dir << ", summary " << batch.summary_path << "\n";
  if (batch.failed > 0) {
    const auto first = std::find_if(batch.meshes.begin(), batch.meshes.end(),
                                    [](const pipeline::MeshSegmentationReport& r) { return !r.segmented(); });
    throw InputError(batch.summary_path, std::to_string(batch.failed) + " of " + std::to_string(meshes) +
                                             " meshes could not be segmented (the first: " + first->error + ")");
  }
}

}  // namespace

void add_segment_command(CLI::App& app, const RuntimeSettings& settings) {
  auto* cmd = app.add_subcommand("segment", "Label the body parts of a mesh with a trained model");
  auto a = std::make_shared<SegmentArgs>();
  cmd->add_option("mesh", a->meshes,
                  "Mesh files (OBJ, OFF, PLY, STL), or with --out-dir also folders, searched for them")
      ->required();
  auto* out = cmd->add_option("-o,--out", a->out, "Output .ply of one mesh; label files and the .png go beside it");
  auto* out_dir = cmd->add_option("--out-dir", a->out_dir,
                                  "Folder for the outputs of every mesh (<name>.ply and its files) and summary.json "
                                  "(per mesh: vertices, faces, time, area share of each part, or its error); a mesh "
                                  "that fails is reported and the rest segmented, the exit code then 3");
  out->excludes(out_dir);
  cmd->add_option("--model", a->models,
                  "Model checkpoint (default: $PATCHSEG_MODEL, else the bundled model); repeated, the models' "
                  "probabilities are averaged")
      ->allow_extra_args(false);
  cmd->add_option("--device", a->device, "OpenCL device: index or name substring");
  cmd->add_option("--tie-break", a->tie_break,
                  "With --face-vote majority, faces whose three vertex labels differ: random (the paper) or "
                  "confident")
      ->check(CLI::IsMember({"random", "confident"}))
      ->capture_default_str();
  cmd->add_option("--max-grid-memory", a->max_grid_mb,
                  "MiB of grid maps held at once; larger meshes are processed in vertex chunks")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20))
      ->capture_default_str();
  add_classification_options(*cmd, a->classification);
  cmd->add_option("--image-size", a->files.image_size, "Pixels per view of the PNG")
      ->check(CLI::Range(64, 4096))
      ->capture_default_str();
  cmd->add_flag("--no-png", a->no_png, "Skip the picture");
  cmd->add_flag("--probabilities", a->files.probabilities,
                "Also write OUT.probabilities.npy: per vertex the class probabilities the labels come from "
                "(float32, #V x 8; what patchseg refine train --predictions reads)");
  cmd->add_flag("--timings", a->timings,
                "Print the wall-clock seconds of each stage (reading, simplification, descriptors, patches, maps, "
                "network, ..., writing) to stderr");
  cmd->add_flag("--html", a->html,
                "Also write OUT.html beside each OUT.ply, a page with the mesh in 3D (patchseg report)");
  cmd->add_option("--min-component-share", a->classification.body.min_component_share,
                  "Connected components of less area than this share of the largest are debris, labelled "
                  "from the nearest point of the body (docs/METHOD.md, \"The body of a raw mesh\")")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--unlabelled-debris{false}", a->classification.label_left_out,
                "Give debris and vertices in no face label 0 (unlabelled) instead of the label of the nearest "
                "point of the body");
  cmd->callback([a, out, out_dir, &settings] {
    if (out->count() == 0 && out_dir->count() == 0) throw CLI::RequiredError("-o,--out or --out-dir");
    if (out_dir->count() > 0) return run_batch(*a, settings);
    if (a->meshes.size() != 1) throw UsageError("-o,--out takes one mesh; several go with --out-dir");
    naming_file(a->meshes.front(), [&] { run_segment(*a, settings); });
  });
}

}  // namespace patchseg::tools
