#include "host/render/mesh_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "host/core/error.hpp"

namespace patchseg {

MeshView front_view() { return MeshView{}; }

MeshView back_view() {
  MeshView view;
  view.direction = Eigen::Vector3d::UnitZ();
  return view;
}

namespace {

MeshView upright_view(const TriangleMesh& mesh, double toward) {
  MeshView view;
  if (mesh.num_vertices() == 0) return view;
  const Eigen::Vector3d extent = (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).transpose();
  int up = 0, depth = 0;
  extent.maxCoeff(&up);
  extent.minCoeff(&depth);
  if (up == depth) depth = (up + 1) % 3;  // a cube: any two axes
  view.up = Eigen::Vector3d::Unit(up);
  view.direction = toward * Eigen::Vector3d::Unit(depth);
  return view;
}

}  // namespace

MeshView upright_front_view(const TriangleMesh& mesh) { return upright_view(mesh, -1.0); }
MeshView upright_back_view(const TriangleMesh& mesh) { return upright_view(mesh, 1.0); }

RgbImage render_mesh(const TriangleMesh& mesh, const FaceData<Rgb>& face_colors, const MeshView& view,
                     const MeshRenderOptions& options) {
  if (static_cast<int>(face_colors.size()) != mesh.num_faces())
    throw Error("rendering: " + std::to_string(face_colors.size()) + " face colours for " +
                std::to_string(mesh.num_faces()) + " faces");
  if (!(view.direction.norm() > 0.0)) throw Error("rendering: zero view direction");
  RgbImage image(options.width, options.height, options.background);
  if (mesh.num_vertices() == 0) return image;

  const Eigen::Vector3d forward = view.direction.normalized();
  Eigen::Vector3d right = forward.cross(view.up);
  if (!(right.norm() > 1e-12)) right = forward.cross(Eigen::Vector3d::UnitX()).cross(forward);
  right.normalize();
  const Eigen::Vector3d up = right.cross(forward);
  Eigen::Vector3d center = view.focus_center;
  double radius = view.focus_radius;
  if (!(radius > 0.0)) {
    const Eigen::Vector3d lo = mesh.vertices.colwise().minCoeff().transpose();
    const Eigen::Vector3d hi = mesh.vertices.colwise().maxCoeff().transpose();
    center = 0.5 * (lo + hi);
    radius = std::max(0.5 * (hi - lo).norm(), 1e-12);
  }
  const double scale = 0.5 * std::min(options.width, options.height) / (1.05 * radius);
  const int n = mesh.num_vertices();
  std::vector<Eigen::Vector3d> screen(n);  // x, y in pixels, depth along forward
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d d = mesh.vertex(v) - center;
    screen[v] = Eigen::Vector3d(0.5 * options.width + scale * d.dot(right), 0.5 * options.height - scale * d.dot(up),
                                d.dot(forward));
  }
  std::vector<double> depth(static_cast<std::size_t>(options.width) * options.height,
                            std::numeric_limits<double>::infinity());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d& a = screen[mesh.faces(f, 0)];
    const Eigen::Vector3d& b = screen[mesh.faces(f, 1)];
    const Eigen::Vector3d& c = screen[mesh.faces(f, 2)];
    const double det = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (det == 0.0) continue;
    const Eigen::Vector3d normal = (mesh.vertex(mesh.faces(f, 1)) - mesh.vertex(mesh.faces(f, 0)))
                                       .cross(mesh.vertex(mesh.faces(f, 2)) - mesh.vertex(mesh.faces(f, 0)))
                                       .normalized();
    const double shade = options.ambient + (1.0 - options.ambient) * std::abs(normal.dot(forward));
    Rgb color = face_colors[f];
    for (auto& channel : color) channel = static_cast<std::uint8_t>(std::clamp(channel * shade, 0.0, 255.0));
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(options.width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(options.height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double qx = x + 0.5 - a.x(), qy = y + 0.5 - a.y();
        const double l1 = (qx * (c - a).y() - qy * (c - a).x()) / det;
        const double l2 = ((b - a).x() * qy - (b - a).y() * qx) / det;
        const double l0 = 1.0 - l1 - l2;
        if (l0 < 0 || l1 < 0 || l2 < 0) continue;
        const double z = l0 * a.z() + l1 * b.z() + l2 * c.z();
        double& stored = depth[static_cast<std::size_t>(y) * options.width + x];
        if (z < stored) {
          stored = z;
          image.set(x, y, color);
        }
      }
  }
  if (options.wireframe) {
    const double bias = 1e-3 * radius;
    for (int f = 0; f < mesh.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& a = screen[mesh.faces(f, k)];
        const Eigen::Vector3d& b = screen[mesh.faces(f, (k + 1) % 3)];
        const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * (b - a).head<2>().norm())));
        for (int i = 0; i <= steps; ++i) {
          const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / steps);
          const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
          if (x < 0 || y < 0 || x >= options.width || y >= options.height) continue;
          if (p.z() <= depth[static_cast<std::size_t>(y) * options.width + x] + bias)
            image.set(x, y, options.wire_color);
        }
      }
  }
  return image;
}

RgbImage render_side_by_side(const TriangleMesh& mesh, const FaceData<Rgb>& face_colors, const MeshView& left,
                             const MeshView& right, const MeshRenderOptions& options) {
  const RgbImage a = render_mesh(mesh, face_colors, left, options);
  const RgbImage b = render_mesh(mesh, face_colors, right, options);
  RgbImage both(a.width + b.width, std::max(a.height, b.height), options.background);
  blit(both, a, 0, 0);
  blit(both, b, a.width, 0);
  return both;
}

}  // namespace patchseg
