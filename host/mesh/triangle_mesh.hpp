#pragma once
// The one mesh type every stage works on, and per-element data typed by the
// element it belongs to, so a per-face array cannot be passed where a
// per-vertex one is expected.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace patchseg {

// #V by 3 vertex positions, in mesh units.
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
// #F by 3 vertex indices per triangle, counter-clockwise seen from outside.
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct TriangleMesh {
  Positions vertices;
  Triangles faces;

  int num_vertices() const { return static_cast<int>(vertices.rows()); }
  int num_faces() const { return static_cast<int>(faces.rows()); }
  Eigen::Vector3d vertex(int v) const { return vertices.row(v).transpose(); }
};

enum class ElementKind { kVertex, kFace, kEdge };

// One value of type T per element of one kind, indexed by element index.
template <ElementKind Kind, typename T>
class ElementData {
 public:
  ElementData() = default;
  explicit ElementData(std::size_t count, const T& value = T()) : values_(count, value) {}
  explicit ElementData(std::vector<T> values) : values_(std::move(values)) {}

  std::size_t size() const { return values_.size(); }
  bool empty() const { return values_.empty(); }
  T& operator[](std::size_t i) { return values_[i]; }
  const T& operator[](std::size_t i) const { return values_[i]; }
  T* data() { return values_.data(); }
  const T* data() const { return values_.data(); }
  auto begin() { return values_.begin(); }
  auto end() { return values_.end(); }
  auto begin() const { return values_.begin(); }
  auto end() const { return values_.end(); }
  const std::vector<T>& values() const { return values_; }
  std::vector<T>& values() { return values_; }
  bool operator==(const ElementData&) const = default;

 private:
  std::vector<T> values_;
};

template <typename T>
using VertexData = ElementData<ElementKind::kVertex, T>;
template <typename T>
using FaceData = ElementData<ElementKind::kFace, T>;
template <typename T>
using EdgeData = ElementData<ElementKind::kEdge, T>;

}  // namespace patchseg
