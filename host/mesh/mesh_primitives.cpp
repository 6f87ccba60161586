#include "host/mesh/mesh_primitives.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "host/core/error.hpp"

namespace patchseg {
namespace {

void require(bool condition, const char* what) {
  if (!condition) throw Error(std::string("invalid primitive parameters: ") + what);
}

// Adds the two triangles of quad (a, b, c, d), counter-clockwise.
void add_quad(std::vector<std::array<int, 3>>& faces, int a, int b, int c, int d) {
  faces.push_back({a, b, c});
  faces.push_back({a, c, d});
}

TriangleMesh to_mesh(const std::vector<Eigen::Vector3d>& points, const std::vector<std::array<int, 3>>& faces) {
  TriangleMesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) mesh.vertices.row(i) = points[i].transpose();
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) mesh.faces(f, k) = faces[f][k];
  return mesh;
}

}  // namespace

TriangleMesh make_plane_grid(int nx, int ny, double width, double height, double jitter, unsigned seed) {
  require(nx >= 1 && ny >= 1 && width > 0 && height > 0, "plane grid needs nx, ny >= 1 and sizes > 0");
  require(jitter >= 0.0 && jitter <= 0.45, "plane jitter must lie in [0, 0.45]");
  const double dx = width / nx;
  const double dy = height / ny;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> offset(-jitter, jitter);
  std::vector<Eigen::Vector3d> points;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      Eigen::Vector3d p(i * dx, j * dy, 0.0);
      if (i > 0 && i < nx && j > 0 && j < ny) {
        p.x() += offset(rng) * dx;
        p.y() += offset(rng) * dy;
      }
      points.push_back(p);
    }
  }
  std::vector<std::array<int, 3>> faces;
  const auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) add_quad(faces, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return to_mesh(points, faces);
}

TriangleMesh make_cylinder(double radius, double height, int around, int rings) {
  require(radius > 0 && height > 0 && around >= 3 && rings >= 1, "cylinder needs around >= 3, rings >= 1");
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r <= rings; ++r) {
    for (int a = 0; a < around; ++a) {
      const double theta = 2.0 * std::numbers::pi * a / around;
      points.emplace_back(radius * std::cos(theta), radius * std::sin(theta), height * r / rings);
    }
  }
  std::vector<std::array<int, 3>> faces;
  const auto id = [around](int a, int r) { return r * around + (a % around); };
  for (int r = 0; r < rings; ++r)
    for (int a = 0; a < around; ++a) add_quad(faces, id(a, r), id(a + 1, r), id(a + 1, r + 1), id(a, r + 1));
  return to_mesh(points, faces);
}

TriangleMesh make_cone(double half_angle, double slant, int around, int rings) {
  require(half_angle > 0 && half_angle < std::numbers::pi / 2 && slant > 0 && around >= 3 && rings >= 1,
          "cone needs 0 < half_angle < pi/2, slant > 0, around >= 3, rings >= 1");
  std::vector<Eigen::Vector3d> points{Eigen::Vector3d::Zero()};
  for (int k = 1; k <= rings; ++k) {
    const double t = slant * k / rings;
    for (int a = 0; a < around; ++a) {
      const double theta = 2.0 * std::numbers::pi * a / around;
      points.emplace_back(t * std::sin(half_angle) * std::cos(theta), t * std::sin(half_angle) * std::sin(theta),
                          t * std::cos(half_angle));
    }
  }
  const auto id = [around](int a, int k) { return 1 + (k - 1) * around + (a % around); };
  std::vector<std::array<int, 3>> faces;
  // The apex fan walks the first ring against the quads' direction, so shared edges agree.
  for (int a = 0; a < around; ++a) faces.push_back({0, id(a + 1, 1), id(a, 1)});
  for (int k = 1; k < rings; ++k)
    for (int a = 0; a < around; ++a) add_quad(faces, id(a, k), id(a + 1, k), id(a + 1, k + 1), id(a, k + 1));
  return to_mesh(points, faces);
}

TriangleMesh make_icosphere(double radius, int levels) {
  require(radius > 0 && levels >= 0 && levels <= 8, "icosphere needs radius > 0 and 0 <= levels <= 8");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> points = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    const auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      points.push_back(0.5 * (points[a] + points[b]));
      return midpoint[key] = static_cast<int>(points.size()) - 1;
    };
    std::vector<std::array<int, 3>> finer;
    for (const auto& [a, b, c] : faces) {
      const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      finer.push_back({a, ab, ca});
      finer.push_back({ab, b, bc});
      finer.push_back({ca, bc, c});
      finer.push_back({ab, bc, ca});
    }
    faces = std::move(finer);
  }
  for (auto& p : points) p = radius * p.normalized();
  return to_mesh(points, faces);
}

}  // namespace patchseg
