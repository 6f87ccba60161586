#include "host/mesh/closest_surface_point.hpp"

#include <algorithm>
#include <limits>

#include "host/core/error.hpp"

namespace patchseg {
namespace {

constexpr int kLeafFaces = 4;

// The point of segment [a, b] nearest to p, as its weight of b (0 at a, 1 at b).
double segment_parameter(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (!(length2 > 0)) return 0;
  return std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
}

double squared_distance_to_box(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return outside.squaredNorm();
}

}  // namespace

Eigen::Vector3d closest_point_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  // Voronoi regions of the corners, then the edges, then the interior
  // (Ericson, Real-Time Collision Detection, 5.1.5).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) {
    const double t = d1 / (d1 - d3);
    return {1 - t, t, 0};
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) {
    const double t = d2 / (d2 - d6);
    return {1 - t, 0, t};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - t, t};
  }
  const double sum = va + vb + vc;
  if (sum > 0) return {va / sum, vb / sum, vc / sum};
  // A degenerate triangle (its corners on a line): the nearest of its edges.
  Eigen::Vector3d best(1, 0, 0);
  double best_distance = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d corners[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    const int next = (k + 1) % 3;
    const double t = segment_parameter(p, corners[k], corners[next]);
    const double distance = (corners[k] + t * (corners[next] - corners[k]) - p).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best.setZero();
      best[k] = 1 - t;
      best[next] += t;
    }
  }
  return best;
}

ClosestSurfacePoint::ClosestSurfacePoint(const TriangleMesh& mesh) : mesh_(mesh) {
  const int nf = mesh.num_faces();
  if (nf == 0) throw Error("closest surface point: the surface has no face");
  std::vector<Eigen::Vector3d> centroids(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    centroids[f] = (mesh.vertex(mesh.faces(f, 0)) + mesh.vertex(mesh.faces(f, 1)) + mesh.vertex(mesh.faces(f, 2))) / 3;
  }
  order_.resize(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) order_[f] = f;
  build(0, nf, centroids);
}

int ClosestSurfacePoint::build(int first, int count, const std::vector<Eigen::Vector3d>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int i = first; i < first + count; ++i) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d v = mesh_.vertex(mesh_.faces(order_[i], k));
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (count <= kLeafFaces) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Split at the median centroid along the box's longest axis.
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](int f, int g) { return centroids[f][axis] < centroids[g][axis]; });
  const int left = build(first, half, centroids);
  const int right = build(first + half, count - half, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

SurfacePoint ClosestSurfacePoint::nearest(const Eigen::Vector3d& point) const {
  SurfacePoint best;
  best.squared_distance = std::numeric_limits<double>::infinity();
  // Depth-first, nearer child first, pruning boxes farther than the best so far.
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    if (squared_distance_to_box(point, node.lo, node.hi) >= best.squared_distance) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int f = order_[i];
        const Eigen::Vector3d a = mesh_.vertex(mesh_.faces(f, 0)), b = mesh_.vertex(mesh_.faces(f, 1)),
                              c = mesh_.vertex(mesh_.faces(f, 2));
        const Eigen::Vector3d w = closest_point_barycentric(point, a, b, c);
        const double distance = (w[0] * a + w[1] * b + w[2] * c - point).squaredNorm();
        if (distance < best.squared_distance) best = {f, w, distance};
      }
      continue;
    }
    const double to_left = squared_distance_to_box(point, nodes_[node.left].lo, nodes_[node.left].hi);
    const double to_right = squared_distance_to_box(point, nodes_[node.right].lo, nodes_[node.right].hi);
    // Pushed last, popped first: the nearer child.
    if (to_left < to_right) {
      stack.push_back(node.right);
      stack.push_back(node.left);
    } else {
      stack.push_back(node.left);
      stack.push_back(node.right);
    }
  }
  return best;
}

}  // namespace patchseg
