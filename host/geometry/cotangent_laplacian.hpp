#pragma once
// The cotangent Laplacian, assembled in one place for every triangulation the
// project meets: a mesh's own triangles (weights from its corner geometry, see
// laplace_beltrami.hpp), a patch cut from it, and an intrinsic
// re-triangulation described only by its edge lengths.

#include <Eigen/Sparse>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

// #F by 3: entry (f, k) is the length of the edge from corner k to corner
// (k + 1) % 3 of face f, in mesh units.
using FaceEdgeLengths = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Edge lengths of the mesh's own triangles.
FaceEdgeLengths face_edge_lengths(const TriangleMesh& mesh);

// Half the cotangent of the angle at corner k of a triangle whose edge
// lengths are l(k) (corner k to k+1), l(k+1), l(k+2): the contribution of
// this face to the weight of the edge opposite corner k. Zero for a
// degenerate triangle (area 0 or lengths violating the triangle inequality).
double half_cotangent(const Eigen::Vector3d& lengths, int corner);

// #V by #V symmetric Laplacian: L(i,j) = -w_ij for an edge, L(i,i) = sum_j
// w_ij, with w_ij summed over the faces on the edge; face f adds
// half_cotangents[f][k] (dimensionless) to the edge opposite its corner k
// (paper eq. for c_ij: w_ij = (cot beta_k + cot beta_l) / 2). Faces with
// skip[f] != 0 add nothing, not even an explicit zero (pass an empty `skip`
// to keep every face). Vertices not in any face get an empty row.
Eigen::SparseMatrix<double> cotangent_laplacian(int num_vertices, const Triangles& faces,
                                                const FaceData<Eigen::Vector3d>& half_cotangents,
                                                const FaceData<unsigned char>& skip = {});

// The same with the weights of half_cotangent() from edge lengths, on every
// face (positive semi-definite when the lengths satisfy the triangle
// inequality).
Eigen::SparseMatrix<double> cotangent_laplacian(int num_vertices, const Triangles& faces,
                                                const FaceEdgeLengths& lengths);

}  // namespace patchseg
