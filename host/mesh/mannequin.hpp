#pragma once
// A procedural human figure with known body-part labels: capsules along a
// posed skeleton, blended into one closed surface and meshed by marching
// tetrahedra. License-free input for the demo, for tests that must see
// learning happen, and for scale tests; never a stand-in for real scans.

#include <array>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

struct MannequinOptions {
  unsigned seed = 0;             // 0: the rest pose; otherwise joint angles drawn from this seed
  double pose_variation = 0.35;  // largest random change of a joint angle, in radians
  double cell_size = 0.035;      // marching grid spacing, in mesh units (the figure is about 1.8 tall)
  double blend = 0.03;           // smooth-union radius where parts meet, in mesh units
};

struct Mannequin {
  TriangleMesh mesh;
  // The part whose capsule is nearest each vertex: 1 head, 2 hand, 3 lower arm,
  // 4 upper arm, 5 torso, 6 upper leg, 7 lower leg, 8 foot.
  VertexData<int> vertex_labels;
};

// Throws patchseg::Error, in plain words, for options make_mannequin refuses:
// a cell size outside (0.005, 0.2) (finer takes minutes, coarser loses the fingers).
void check_mannequin_options(const MannequinOptions& options);

Mannequin make_mannequin(const MannequinOptions& options = {});

}  // namespace patchseg
