#pragma once
// Smoothing of class probabilities over a mesh before the labels are taken:
// each iteration replaces an element's probabilities by the average of its
// own and the (weighted) mean of its neighbours', so that an isolated element
// the classifier got wrong is outvoted by its neighbourhood while a boundary
// between parts, where whole sides agree, moves little. The rows stay
// probability distributions.
//
// Per vertex the neighbours are the edge neighbours, all weighing the same.
// Per face (the face labels, host/eval/face_vote.hpp) they are the faces
// across its edges, each weighted by the length of the edge they share: a
// face's label then follows the neighbours it has most boundary with, so a
// sliver touching a part at a corner of an edge counts for little.

#include "host/mesh/class_probabilities.hpp"

namespace patchseg {

// probabilities  one row per vertex of `mesh`; smoothed in place
// iterations     0 leaves them as they are
// Throws patchseg::Error when the row count disagrees or iterations < 0.
void smooth_vertex_probabilities(const TriangleMesh& mesh, VertexProbabilities& probabilities, int iterations);

// mesh           the vertices and the faces whose probabilities these are
// probabilities  one row per face of `mesh`; smoothed in place
// Faces share an edge when they have its two vertices (more than two faces
// on a non-manifold edge are all neighbours). Throws patchseg::Error as above.
void smooth_face_probabilities(const TriangleMesh& mesh, FaceProbabilities& probabilities, int iterations);

}  // namespace patchseg
