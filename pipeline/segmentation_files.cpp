#include "pipeline/segmentation_files.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/dataset/body_part_label.hpp"
#include "host/dataset/label_file.hpp"
#include "host/descriptors/npy_writer.hpp"
#include "host/mesh/mesh_writer.hpp"
#include "host/render/color_legend.hpp"
#include "host/render/mesh_renderer.hpp"
#include "host/render/png_writer.hpp"

namespace patchseg::pipeline {
namespace {

// The front and the back, above a legend of the parts' colours (with
// "unlabelled" where faces were left label 0).
void write_pictures(const TriangleMesh& mesh, const FaceData<int>& face_labels, int size, const std::string& path) {
  FaceData<Rgb> colors(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) colors[f] = body_part_color(face_labels[f]);
  MeshRenderOptions options;
  options.width = options.height = size;
  std::vector<LegendEntry> legend;
  for (int l = kFirstBodyPart; l < kFirstBodyPart + kNumBodyParts; ++l)
    legend.push_back({body_part_name(l), body_part_color(l)});
  if (std::any_of(face_labels.begin(), face_labels.end(), [](int l) { return !is_body_part_label(l); }))
    legend.push_back({"unlabelled", body_part_color(0)});
  const RgbImage views = render_side_by_side(mesh, colors, upright_front_view(mesh), upright_back_view(mesh), options);
  write_png(with_color_legend(views, legend, std::clamp(size / 36, 10, 28)), path);
}

}  // namespace

std::string companion_path(const std::string& out, const std::string& extension) {
  return std::filesystem::path(out).replace_extension(extension).string();
}

void check_segmentation_output(const std::string& out) {
  if (std::filesystem::path(out).extension() != ".ply") {
    throw InputError(out, "the output must be a .ply file (it carries colours and labels)");
  }
  // The folder is made when the files are written; a file in its way fails now, before any work.
  const std::filesystem::path folder = std::filesystem::absolute(out).parent_path();
  std::error_code ec;
  for (std::filesystem::path above = folder; !above.empty(); above = above.parent_path()) {
    if (std::filesystem::exists(above, ec)) {
      if (!std::filesystem::is_directory(above, ec))
        throw InputError(out, "cannot make the folder " + folder.string() + ": " + above.string() + " is a file");
      break;
    }
    if (above == above.parent_path()) break;
  }
}

void write_segmentation_files(const std::string& out, const ValidatedMesh& mesh, const Segmentation& s,
                              const SegmentationFileOptions& options) {
  check_segmentation_output(out);
  MeshAttributes attributes;
  attributes.vertex_labels = s.vertex_labels;
  attributes.face_labels = s.face_labels;
  attributes.vertex_confidence = s.vertex_confidence;
  attributes.vertex_colors = VertexData<Rgb>(mesh.input.num_vertices());
  for (int v = 0; v < mesh.input.num_vertices(); ++v) attributes.vertex_colors[v] = body_part_color(s.vertex_labels[v]);
  attributes.face_colors = FaceData<Rgb>(mesh.input.num_faces());
  for (int f = 0; f < mesh.input.num_faces(); ++f) attributes.face_colors[f] = body_part_color(s.face_labels[f]);
  write_mesh(out, mesh.input, attributes);
  write_label_file(companion_path(out, ".vertex.txt"), s.vertex_labels.values());
  write_label_file(companion_path(out, ".face.txt"), s.face_labels.values());
  write_file_atomically(companion_path(out, ".confidence.txt"), [&](std::ostream& o) {
    o << std::setprecision(6);
    for (const float c : s.vertex_confidence) o << c << "\n";
  });
  if (options.probabilities) {
    write_npy_float32(companion_path(out, ".probabilities.npy"), s.probabilities.values().data(),
                      s.probabilities.rows(), static_cast<std::size_t>(s.probabilities.classes()));
  }
  if (options.picture) write_pictures(mesh.input, s.face_labels, options.image_size, companion_path(out, ".png"));
}

}  // namespace patchseg::pipeline
