#include "host/mesh/mannequin.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>
#include <vector>

#include "host/core/error.hpp"

namespace patchseg {
namespace {

struct Capsule {
  Eigen::Vector3d a, b;
  double radius;
  int label;
};

double capsule_distance(const Capsule& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = c.b - c.a;
  const double t = std::clamp((p - c.a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (p - (c.a + t * ab)).norm() - c.radius;
}

// Polynomial smooth minimum (blends two distances within `k` of each other).
double smooth_min(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1.0 - h);
}

// Rotates `v` about the axis `axis` (unit) by `angle`.
Eigen::Vector3d rotate(const Eigen::Vector3d& v, const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis) * v;
}

// The skeleton: y up, x to the figure's left, z forward; feet at y = 0.
std::vector<Capsule> posed_capsules(const MannequinOptions& options) {
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> jitter(-options.pose_variation, options.pose_variation);
  const auto angle = [&](double rest) { return options.seed == 0 ? rest : rest + jitter(rng); };
  const Eigen::Vector3d forward(0, 0, 1);
  std::vector<Capsule> parts;
  parts.push_back({{0, 1.0, 0}, {0, 1.42, 0}, 0.15, 5});   // torso
  parts.push_back({{0, 1.50, 0}, {0, 1.52, 0}, 0.05, 5});  // neck, part of the torso
  parts.push_back({{0, 1.66, 0}, {0, 1.70, 0}, 0.11, 1});  // head
  for (const double side : {1.0, -1.0}) {
    // Arms hang down and out from the shoulders, elbows bend forward.
    const Eigen::Vector3d shoulder(side * 0.2, 1.43, 0);
    // Arms and legs only ever move away from the body and from each other,
    // so no pose closes a loop between limbs (the surface stays a sphere).
    const double elevation = std::abs(angle(0.0)) + 0.6;
    const Eigen::Vector3d upper_dir = rotate(Eigen::Vector3d(0, -1, 0), forward, side * elevation);
    const Eigen::Vector3d elbow = shoulder + 0.3 * upper_dir;
    const Eigen::Vector3d lower_dir =
        rotate(upper_dir, Eigen::Vector3d(side, 0, 0).cross(upper_dir).normalized(), angle(0.3));
    const Eigen::Vector3d wrist = elbow + 0.27 * lower_dir;
    parts.push_back({shoulder, elbow, 0.06, 4});
    parts.push_back({elbow, wrist, 0.05, 3});
    parts.push_back({wrist + 0.02 * lower_dir, wrist + 0.13 * lower_dir, 0.045, 2});
    // Legs from the hips, knees bend backward, feet point forward.
    const Eigen::Vector3d hip(side * 0.1, 0.95, 0);
    const Eigen::Vector3d thigh_dir =
        rotate(Eigen::Vector3d(0, -1, 0), forward, side * (0.08 + 0.5 * std::abs(angle(0.0))));
    const Eigen::Vector3d knee = hip + 0.45 * rotate(thigh_dir, Eigen::Vector3d(1, 0, 0), -angle(0.0));
    const Eigen::Vector3d ankle = knee + Eigen::Vector3d(0, -0.42, -0.02 * angle(1.0));
    parts.push_back({hip, knee, 0.085, 6});
    parts.push_back({knee, ankle, 0.065, 7});
    parts.push_back({ankle + Eigen::Vector3d(0, -0.03, 0), ankle + Eigen::Vector3d(0, -0.03, 0.16), 0.045, 8});
  }
  return parts;
}

}  // namespace

void check_mannequin_options(const MannequinOptions& options) {
  if (!(options.cell_size > 0.005 && options.cell_size < 0.2))
    throw Error("the cell size must lie in (0.005, 0.2), not " + std::to_string(options.cell_size));
}

Mannequin make_mannequin(const MannequinOptions& options) {
  check_mannequin_options(options);
  const std::vector<Capsule> parts = posed_capsules(options);
  const auto field = [&](const Eigen::Vector3d& p) {
    double d = capsule_distance(parts[0], p);
    for (std::size_t i = 1; i < parts.size(); ++i) d = smooth_min(d, capsule_distance(parts[i], p), options.blend);
    return d;
  };

  Eigen::Vector3d lo(1e9, 1e9, 1e9), hi(-1e9, -1e9, -1e9);
  for (const auto& c : parts) {
    lo = lo.cwiseMin(c.a.cwiseMin(c.b) - Eigen::Vector3d::Constant(c.radius + 0.05));
    hi = hi.cwiseMax(c.a.cwiseMax(c.b) + Eigen::Vector3d::Constant(c.radius + 0.05));
  }
  const double h = options.cell_size;
  const Eigen::Vector3i n = ((hi - lo) / h).array().ceil().cast<int>() + 1;
  const auto grid_index = [&](int i, int j, int k) { return (static_cast<long long>(k) * n.y() + j) * n.x() + i; };
  const auto grid_point = [&](long long id) {
    const int i = static_cast<int>(id % n.x());
    const int j = static_cast<int>((id / n.x()) % n.y());
    const int k = static_cast<int>(id / (static_cast<long long>(n.x()) * n.y()));
    return Eigen::Vector3d(lo + h * Eigen::Vector3d(i, j, k));
  };
  std::vector<double> values(static_cast<std::size_t>(n.x()) * n.y() * n.z());
  for (long long id = 0; id < static_cast<long long>(values.size()); ++id) values[id] = field(grid_point(id));

  // Marching tetrahedra: six tetrahedra per cube around its main diagonal, so
  // neighbouring cubes split their shared faces the same way.
  static const int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  std::vector<Eigen::Vector3d> points;
  std::unordered_map<long long, int> edge_vertex;
  std::vector<std::array<int, 3>> faces;
  const long long total = static_cast<long long>(values.size());
  const auto crossing = [&](long long a, long long b) {
    if (a > b) std::swap(a, b);
    const auto [it, inserted] = edge_vertex.try_emplace(a * total + b, static_cast<int>(points.size()));
    if (inserted) {
      // Kept away from the grid corners so no triangle collapses to a point.
      const double t = std::clamp(values[a] / (values[a] - values[b]), 0.05, 0.95);
      points.push_back(grid_point(a) + t * (grid_point(b) - grid_point(a)));
    }
    return it->second;
  };
  const auto emit = [&](int p, int q, int r, const Eigen::Vector3d& outward) {
    const Eigen::Vector3d normal = (points[q] - points[p]).cross(points[r] - points[p]);
    if (normal.dot(outward) < 0) std::swap(q, r);
    faces.push_back({p, q, r});
  };
  for (int k = 0; k + 1 < n.z(); ++k) {
    for (int j = 0; j + 1 < n.y(); ++j) {
      for (int i = 0; i + 1 < n.x(); ++i) {
        long long corner[8];
        for (int c = 0; c < 8; ++c) corner[c] = grid_index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
        for (const auto& tet : kTets) {
          std::vector<long long> inside, outside;
          for (int c : tet) (values[corner[c]] < 0 ? inside : outside).push_back(corner[c]);
          if (inside.empty() || outside.empty()) continue;
          Eigen::Vector3d in_center = Eigen::Vector3d::Zero(), out_center = Eigen::Vector3d::Zero();
          for (auto c : inside) in_center += grid_point(c) / inside.size();
          for (auto c : outside) out_center += grid_point(c) / outside.size();
          const Eigen::Vector3d outward = out_center - in_center;
          if (inside.size() == 1 || outside.size() == 1) {
            const auto& lone = inside.size() == 1 ? inside : outside;
            const auto& rest = inside.size() == 1 ? outside : inside;
            emit(crossing(lone[0], rest[0]), crossing(lone[0], rest[1]), crossing(lone[0], rest[2]), outward);
          } else {
            const int a = crossing(inside[0], outside[0]), b = crossing(inside[0], outside[1]);
            const int c = crossing(inside[1], outside[1]), d = crossing(inside[1], outside[0]);
            emit(a, b, c, outward);
            emit(a, c, d, outward);
          }
        }
      }
    }
  }

  Mannequin out;
  out.mesh.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  out.vertex_labels = VertexData<int>(points.size());
  for (std::size_t v = 0; v < points.size(); ++v) {
    out.mesh.vertices.row(v) = points[v].transpose();
    std::size_t nearest = 0;
    for (std::size_t c = 1; c < parts.size(); ++c)
      if (capsule_distance(parts[c], points[v]) < capsule_distance(parts[nearest], points[v])) nearest = c;
    out.vertex_labels[v] = parts[nearest].label;
  }
  out.mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c) out.mesh.faces(f, c) = faces[f][c];
  return out;
}

}  // namespace patchseg
