// patchseg segment MESH -o OUT.ply [--model FILE]: body-part labels of any
// supported mesh file, written as OUT.ply, the label files and OUT.png
// (pipeline/segmentation_files.hpp).

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "host/cl/device_context.hpp"
#include "host/core/error.hpp"
#include "host/core/file_context.hpp"
#include "host/dataset/body_part_label.hpp"
#include "pipeline/segmentation_files.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/segment_options.hpp"

namespace patchseg::tools {
namespace {

struct SegmentArgs {
  std::string mesh, out, device, tie_break = "random";
  std::vector<std::string> models;
  std::size_t max_grid_mb = 1024;
  pipeline::SegmentOptions classification;
  int image_size = 512;
  bool no_png = false;
};

void run_segment(const SegmentArgs& a, const RuntimeSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  pipeline::check_segmentation_output(a.out);
  const ValidatedMesh mesh = load_mesh(a.mesh);
  // Components and vertices in no face are reported once, by what the body left out.
  for (const MeshIssue& issue : mesh.issues) {
    if (issue.problem != MeshProblem::kIsolatedVertex && issue.problem != MeshProblem::kSeveralComponents)
      std::cerr << "patchseg: " << a.mesh << ": " << describe(issue) << "\n";
  }
  const std::vector<std::string> models = a.models.empty() ? std::vector{default_model_path(settings)} : a.models;
  for (const std::string& path : models) {
    if (!std::filesystem::exists(path)) {
      throw InputError(path, "no such model (train one with patchseg train, or pass --model)");
    }
  }
  cl::DeviceContext context = cl::DeviceContext::from_options(settings.device_options(a.device));
  pipeline::Segmenter segmenter(context, models);

  pipeline::SegmentOptions options = a.classification;
  options.max_grid_bytes = a.max_grid_mb << 20;
  options.vote.tie_break = parse_vote_tie_break(a.tie_break);
  options.on_progress = [](int done, int total) {
    std::cerr << "segment: " << done << "/" << total << " grids classified\n";
  };
  const pipeline::Segmentation s = segmenter.segment(mesh, options);
  if (const std::string warning = pipeline::body_warning(s.body, options.label_left_out); !warning.empty())
    std::cerr << "patchseg: " << a.mesh << ": warning: " << warning << "\n";

  pipeline::write_segmentation_files(a.out, mesh, s, {!a.no_png, a.image_size});

  std::array<int, kNumBodyParts> counts{};
  for (const int l : s.face_labels) ++counts[body_part_slot(l)];
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "segmented " << a.mesh << ": " << mesh.input.num_vertices() << " vertices, " << mesh.input.num_faces()
            << " faces in " << std::fixed << std::setprecision(1) << seconds << " s ("
            << (s.classified_vertices < s.body.vertices
                    ? "classified on a simplification to " + std::to_string(s.classified_vertices) + " vertices, "
                    : "")
            << s.chunks << (s.chunks == 1 ? " chunk" : " chunks") << (models.size() == 1 ? ", model" : ", models");
  for (const std::string& path : models) std::cout << " " << path;
  std::cout << ")\nfaces per part:";
  for (int l = kFirstBodyPart; l < kFirstBodyPart + kNumBodyParts; ++l)
    std::cout << " " << body_part_name(l) << " " << counts[body_part_slot(l)] << ";";
  std::cout << "\nwrote " << a.out << (a.no_png ? "" : ", " + pipeline::companion_path(a.out, ".png"))
            << " and the label files " << pipeline::companion_path(a.out, ".{vertex,face,confidence}.txt") << "\n";
}

}  // namespace

void add_segment_command(CLI::App& app, const RuntimeSettings& settings) {
  auto* cmd = app.add_subcommand("segment", "Label the body parts of a mesh with a trained model");
  auto a = std::make_shared<SegmentArgs>();
  cmd->add_option("mesh", a->mesh, "Mesh file (OBJ, OFF, PLY, STL)")->required();
  cmd->add_option("-o,--out", a->out, "Output .ply; label files and the .png go beside it")->required();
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
  cmd->add_option("--image-size", a->image_size, "Pixels per view of the PNG")
      ->check(CLI::Range(64, 4096))
      ->capture_default_str();
  cmd->add_flag("--no-png", a->no_png, "Skip the picture");
  cmd->add_option("--min-component-share", a->classification.body.min_component_share,
                  "Connected components of less area than this share of the largest are debris, labelled "
                  "from the nearest point of the body (docs/METHOD.md, \"The body of a raw mesh\")")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--unlabelled-debris{false}", a->classification.label_left_out,
                "Give debris and vertices in no face label 0 (unlabelled) instead of the label of the nearest "
                "point of the body");
  cmd->callback([a, &settings] { naming_file(a->mesh, [&] { run_segment(*a, settings); }); });
}

}  // namespace patchseg::tools
