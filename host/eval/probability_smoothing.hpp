#pragma once
// Smoothing of per-vertex class probabilities over the mesh before the
// labels are taken: each iteration replaces a vertex's probabilities by the
// average of its own and the mean of its edge neighbours', so that an
// isolated vertex the classifier got wrong is outvoted by its neighbourhood
// while a boundary between parts, where whole sides agree, moves little.
// The rows stay probability distributions.

#include <vector>

#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

// probabilities  #V x classes, row-major; smoothed in place
// iterations     0 leaves them as they are
// Throws patchseg::Error when the sizes disagree or iterations < 0.
void smooth_vertex_probabilities(const TriangleMesh& mesh, std::vector<float>& probabilities, int classes,
                                 int iterations);

}  // namespace patchseg
