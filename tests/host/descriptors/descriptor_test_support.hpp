#pragma once
// Tolerances and generated meshes shared by the descriptor tests.

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "host/mesh/mesh_primitives.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg::test {

// Tolerances, defined once.
// Lanczos against the dense generalized solver (relative, eigenvalues).
constexpr double kSolverAgreement = 1e-8;
// Residual |L phi - lambda M phi| / (|lambda| |M phi|) of a returned eigenpair, for lambda > 0.
constexpr double kEigenResidual = 1e-6;
// Discrete spectrum of an icosphere (2562 vertices) against l(l+1)/R^2, relative, l <= 4.
constexpr double kSphereSpectrum = 0.01;
// Curvature of an icosphere with 2562 vertices against 1/R and 1/R^2, relative.
constexpr double kSphereCurvature = 0.02;
// Curvature of a cylinder's interior vertices against 0 and 1/R, relative to 1/R.
constexpr double kCylinderCurvature = 0.02;
// Mean relative error of the farthest-point AGD quadrature against the exact value.
constexpr double kAgdQuadrature = 0.01;
// Exact AGD of an icosphere with 642 vertices against pi R / 2, relative (the
// polyhedral geodesics are shorter: 0.23 % here, 0.06 % at 2562 vertices).
constexpr double kSphereAgd = 0.005;
// Normalized channels after a rigid motion, reindexing or uniform scaling (absolute, in [0, 1]).
constexpr double kNormalizedInvariance = 1e-4;
// Raw channels that must agree up to round-off and solver tolerance (relative).
constexpr double kRawAgreement = 1e-6;

// An irregular closed surface with no symmetry: an icosphere stretched to an
// ellipsoid with semi-axes (1, 0.7, 0.5) and bent by z += 0.25 x^2 + 0.15 x^3 + 0.1 y.
inline TriangleMesh make_bent_ellipsoid(int levels) {
  TriangleMesh mesh = make_icosphere(1.0, levels);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    Eigen::Vector3d p = mesh.vertex(v);
    p = Eigen::Vector3d(p.x(), 0.7 * p.y(), 0.5 * p.z());
    p.z() += 0.25 * p.x() * p.x() + 0.15 * p.x() * p.x() * p.x() + 0.1 * p.y();
    mesh.vertices.row(v) = p.transpose();
  }
  return mesh;
}

// `a` and `b` as one mesh (b's vertices after a's).
inline TriangleMesh merge_meshes(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m;
  m.vertices.resize(a.num_vertices() + b.num_vertices(), 3);
  m.vertices << a.vertices, b.vertices;
  m.faces.resize(a.num_faces() + b.num_faces(), 3);
  m.faces << a.faces, (b.faces.array() + a.num_vertices()).matrix();
  return m;
}

inline TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Matrix3d& linear,
                                const Eigen::Vector3d& offset) {
  TriangleMesh m = mesh;
  for (int v = 0; v < m.num_vertices(); ++v) m.vertices.row(v) = (linear * mesh.vertex(v) + offset).transpose();
  return m;
}

inline Eigen::Matrix3d some_rotation() {
  return (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
          Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A seeded random permutation of the vertices and of the faces; new vertex
// i is old vertex perm[i].
struct Reindexed {
  TriangleMesh mesh;
  std::vector<int> old_of_new;
};

inline Reindexed reindexed(const TriangleMesh& mesh, unsigned seed) {
  std::mt19937 rng(seed);
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<int> perm(nv), new_of_old(nv), face_perm(nf);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::iota(face_perm.begin(), face_perm.end(), 0);
  std::shuffle(face_perm.begin(), face_perm.end(), rng);
  Reindexed r;
  r.mesh.vertices.resize(nv, 3);
  for (int i = 0; i < nv; ++i) {
    r.mesh.vertices.row(i) = mesh.vertices.row(perm[i]);
    new_of_old[perm[i]] = i;
  }
  r.mesh.faces.resize(nf, 3);
  for (int f = 0; f < nf; ++f) {
    // Rotate the corners too (keeps the orientation).
    const int shift = f % 3;
    for (int k = 0; k < 3; ++k) r.mesh.faces(f, k) = new_of_old[mesh.faces(face_perm[f], (k + shift) % 3)];
  }
  r.old_of_new = perm;
  return r;
}

// Faces with reversed orientation.
inline TriangleMesh flipped(const TriangleMesh& mesh) {
  TriangleMesh m = mesh;
  m.faces.col(1).swap(m.faces.col(2));
  return m;
}

}  // namespace patchseg::test
