// patchseg segment MESH -o OUT.ply [--model FILE]: body-part labels of any
// supported mesh file. Writes OUT.ply (the input's vertices and triangles
// with a colour and the label per vertex and face, and the vertex
// confidences), the label files OUT.vertex.txt, OUT.face.txt and
// OUT.confidence.txt (the prediction format `patchseg evaluate --pred`
// reads) and OUT.png, the coloured mesh from the front and the back.

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "host/cl/device_context.hpp"
#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/dataset/body_part_label.hpp"
#include "host/dataset/label_file.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "host/mesh/mesh_writer.hpp"
#include "host/render/mesh_renderer.hpp"
#include "host/render/png_writer.hpp"
#include "pipeline/segmenter.hpp"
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

std::string replace_extension(const std::string& path, const std::string& extension) {
  return std::filesystem::path(path).replace_extension(extension).string();
}

void write_pictures(const TriangleMesh& mesh, const FaceData<int>& face_labels, int size,
                    const std::string& path) {
  FaceData<Rgb> colors(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) colors[f] = body_part_color(face_labels[f]);
  MeshRenderOptions options;
  options.width = options.height = size;
  const RgbImage front = render_mesh(mesh, colors, upright_front_view(mesh), options);
  const RgbImage back = render_mesh(mesh, colors, upright_back_view(mesh), options);
  RgbImage both(2 * size, size);
  blit(both, front, 0, 0);
  blit(both, back, size, 0);
  write_png(both, path);
}

void run_segment(const SegmentArgs& a, const RuntimeSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  if (std::filesystem::path(a.out).extension() != ".ply") {
    throw InputError(a.out, "the output must be a .ply file (it carries colours and labels)");
  }
  const std::filesystem::path folder = std::filesystem::absolute(a.out).parent_path();
  if (!std::filesystem::is_directory(folder)) {
    throw InputError(a.out, "the folder " + folder.string() + " does not exist");
  }
  const ValidatedMesh mesh = load_mesh(a.mesh);
  for (const MeshIssue& issue : mesh.issues) std::cerr << "patchseg: " << a.mesh << ": " << describe(issue) << "\n";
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
  const pipeline::Segmentation s = segmenter.segment(mesh.working, mesh.input.faces, options);

  MeshAttributes attributes;
  attributes.vertex_labels = s.vertex_labels;
  attributes.face_labels = s.face_labels;
  attributes.vertex_confidence = s.vertex_confidence;
  attributes.vertex_colors = VertexData<Rgb>(mesh.input.num_vertices());
  for (int v = 0; v < mesh.input.num_vertices(); ++v) attributes.vertex_colors[v] = body_part_color(s.vertex_labels[v]);
  attributes.face_colors = FaceData<Rgb>(mesh.input.num_faces());
  for (int f = 0; f < mesh.input.num_faces(); ++f) attributes.face_colors[f] = body_part_color(s.face_labels[f]);
  write_mesh(a.out, mesh.input, attributes);
  write_label_file(replace_extension(a.out, ".vertex.txt"),
                   std::vector<int>(s.vertex_labels.begin(), s.vertex_labels.end()));
  write_label_file(replace_extension(a.out, ".face.txt"),
                   std::vector<int>(s.face_labels.begin(), s.face_labels.end()));
  write_file_atomically(replace_extension(a.out, ".confidence.txt"), [&](std::ostream& o) {
    o << std::setprecision(6);
    for (const float c : s.vertex_confidence) o << c << "\n";
  });
  if (!a.no_png) write_pictures(mesh.input, s.face_labels, a.image_size, replace_extension(a.out, ".png"));

  std::array<int, kNumBodyParts> counts{};
  for (const int l : s.face_labels) ++counts[body_part_slot(l)];
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "segmented " << a.mesh << ": " << mesh.input.num_vertices() << " vertices, "
            << mesh.input.num_faces() << " faces in " << std::fixed << std::setprecision(1) << seconds
            << " s (" << (s.classified_vertices < mesh.working.num_vertices()
                              ? "classified on a simplification to " + std::to_string(s.classified_vertices) +
                                    " vertices, "
                              : "")
            << s.chunks << (s.chunks == 1 ? " chunk" : " chunks") << (models.size() == 1 ? ", model" : ", models");
  for (const std::string& path : models) std::cout << " " << path;
  std::cout << ")\nfaces per part:";
  for (int l = kFirstBodyPart; l < kFirstBodyPart + kNumBodyParts; ++l)
    std::cout << " " << body_part_name(l) << " " << counts[body_part_slot(l)] << ";";
  std::cout << "\nwrote " << a.out << (a.no_png ? "" : ", " + replace_extension(a.out, ".png"))
            << " and the label files " << replace_extension(a.out, ".{vertex,face,confidence}.txt") << "\n";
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
  cmd->callback([a, &settings] { run_segment(*a, settings); });
}

}  // namespace patchseg::tools
