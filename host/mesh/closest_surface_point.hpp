#pragma once
// The point of a triangle surface nearest to a query point: a bounding-volume
// hierarchy over the triangles (median splits, four triangles a leaf), so a
// query costs about log #F triangle tests and building it O(#F log #F) time
// and O(#F) memory. Carries labels from a segmented surface to points off it
// (scan debris, stray vertices).

#include <Eigen/Core>
#include <vector>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

struct SurfacePoint {
  int face = -1;                                          // the nearest triangle
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // of the nearest point, in that triangle's corners
  double squared_distance = 0;
};

// The point of triangle (a, b, c) nearest to p, as barycentric weights of a,
// b, c (degenerate triangles fall back to their nearest edge).
Eigen::Vector3d closest_point_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c);

class ClosestSurfacePoint {
 public:
  // Indexes every face of `mesh` (which must outlive this object); throws
  // patchseg::Error when the mesh has no face.
  explicit ClosestSurfacePoint(const TriangleMesh& mesh);

  SurfacePoint nearest(const Eigen::Vector3d& point) const;

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int first = 0, count = 0;  // leaf: faces order_[first, first + count); inner: count = 0
    int left = -1, right = -1;
  };
  int build(int first, int count, const std::vector<Eigen::Vector3d>& centroids);

  const TriangleMesh& mesh_;
  std::vector<int> order_;  // face indices, grouped by leaf
  std::vector<Node> nodes_;
};

}  // namespace patchseg
