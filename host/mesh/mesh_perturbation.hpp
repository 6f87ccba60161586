#pragma once
// The defects of raw scans, put on a clean mesh so that a segmentation's
// robustness to them can be measured: measurement noise on the positions,
// holes (faces missing) and debris (small pieces and stray points away from
// the body). Every draw comes from one seed (a mesh's name mixed in by the
// caller), so a copy can be made again exactly, and each defect draws from a
// stream of its own: changing one amount does not move the others.

#include <cstdint>
#include <string>
#include <vector>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

enum class NoiseDirection {
  // Along the area-weighted vertex normal of the clean mesh: the error of a
  // depth measurement, which changes the surface (and its curvatures); the
  // default.
  kNormal,
  // Independently along x, y and z: also slides vertices along the surface,
  // which reshapes the triangles more than the surface.
  kIsotropic,
};

std::string to_string(NoiseDirection direction);
// "normal" or "isotropic"; throws patchseg::Error otherwise.
NoiseDirection parse_noise_direction(const std::string& name);

struct MeshPerturbationOptions {
  // Standard deviation of the Gaussian displacement, as a fraction of the
  // bounding-box diagonal (per coordinate for kIsotropic); 0: no noise.
  double noise = 0.0;
  NoiseDirection noise_direction = NoiseDirection::kNormal;
  // Share of the faces removed, chosen uniformly at random, in [0, 1): holes.
  // The vertices stay (those left in no face become isolated vertices), so
  // vertex i of the copy is vertex i of the clean mesh.
  double hole_fraction = 0.0;
  // Small triangles added away from the body, each an equilateral triangle
  // of side debris_size x the diagonal, centred at a point uniform in the
  // bounding box and oriented at random, with three vertices of its own.
  int debris_faces = 0;
  double debris_size = 0.01;
  // Vertices in no face, uniform in the bounding box.
  int stray_vertices = 0;
};

// mesh          #V by 3 positions, #F triangles
// Returns the perturbed mesh: its first #V vertices are the mesh's (moved by
// the noise), then 3 per debris face, then the stray vertices; its faces are
// the kept faces in their order, then the debris faces.
struct MeshPerturbation {
  TriangleMesh mesh;
  // Per face of `mesh`: the index of the face of the input it is, or -1 for a
  // debris face.
  FaceData<int> source_face;
};

// The seed of one mesh's draws, from a user's seed and the mesh's name
// alone: a mesh is perturbed the same whichever meshes are copied with it.
std::uint64_t perturbation_seed(const std::string& mesh_name, std::uint64_t seed);

// Throws patchseg::Error for an amount out of range (negative, a hole
// fraction of 1 or more, a debris size that is not positive) or an empty mesh.
MeshPerturbation perturb_mesh(const TriangleMesh& mesh, const MeshPerturbationOptions& options, std::uint64_t seed);

// The length of the diagonal of the mesh's axis-aligned bounding box, in mesh
// units (0 for a mesh without vertices).
double bounding_box_diagonal(const TriangleMesh& mesh);

}  // namespace patchseg
