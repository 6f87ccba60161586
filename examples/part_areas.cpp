// part_areas MESH [OUT.ply]: segments MESH with PatchSeg's bundled model and
// prints each body part's share of the surface area; with OUT.ply, also
// writes the files `patchseg segment` writes. Exits with patchseg's codes.

#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <patchseg/patchseg.hpp>
#include <vector>

namespace {

// Area of triangle f of `vertices` (#V*3) and `faces` (#F*3).
double triangle_area(const std::vector<double>& vertices, const std::vector<int>& faces, std::size_t f) {
  const double* a = &vertices[3 * static_cast<std::size_t>(faces[3 * f])];
  const double* b = &vertices[3 * static_cast<std::size_t>(faces[3 * f + 1])];
  const double* c = &vertices[3 * static_cast<std::size_t>(faces[3 * f + 2])];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: part_areas MESH [OUT.ply]\n";
    return 2;
  }
  try {
    const patchseg::api::Mesh mesh = patchseg::api::Mesh::read(argv[1]);
    patchseg::api::Segmenter segmenter;
    const patchseg::api::Segmentation s = segmenter.segment(mesh);
    for (const std::string& warning : s.warnings) std::cerr << "part_areas: warning: " << warning << "\n";

    const std::vector<double> vertices = mesh.vertices();
    const std::vector<int> faces = mesh.faces();
    std::array<double, patchseg::api::kNumBodyParts + 1> area{};  // by label, 0: unlabelled
    double total = 0;
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      const double a = triangle_area(vertices, faces, f);
      area[static_cast<std::size_t>(s.face_labels[f])] += a;
      total += a;
    }
    std::cout << mesh.name() << ": " << mesh.num_vertices() << " vertices, " << mesh.num_faces() << " faces, model "
              << segmenter.models().front() << "\n";
    for (int label = 0; label <= patchseg::api::kNumBodyParts; ++label) {
      if (label == 0 && area[0] == 0) continue;
      std::printf("%-10s %6.2f%% of the area\n", patchseg::api::body_part_name(label).c_str(),
                  100 * area[static_cast<std::size_t>(label)] / total);
    }
    if (argc == 3) {
      patchseg::api::write_outputs(argv[2], mesh, s);
      std::cout << "wrote " << argv[2] << " and its label files\n";
    }
  } catch (const patchseg::api::Error& e) {
    std::cerr << "part_areas: error: " << e.what() << "\n";
    return e.exit_code();
  }
  return 0;
}
