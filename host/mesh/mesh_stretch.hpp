#pragma once
// Anisotropic stretching of a mesh along its coordinate axes: a training-data
// augmentation that changes the intrinsic geometry (limb lengths, girth) the
// way body proportions differ between people, which rotations and uniform
// scales (invisible to the descriptors) cannot.

#include <cstdint>
#include <string>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

// Factors along x, y and z, each uniform in [1 - amount, 1 + amount], drawn
// from `seed` and the mesh's name alone: a mesh gets the same factors
// whichever other meshes are stretched with it. amount must be in [0, 0.9].
Eigen::Vector3d stretch_factors(const std::string& mesh_name, double amount, std::uint64_t seed);

// The mesh with every vertex's coordinates multiplied by `factors`.
TriangleMesh stretch_mesh(const TriangleMesh& mesh, const Eigen::Vector3d& factors);

}  // namespace patchseg
