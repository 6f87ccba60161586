#pragma once
// Adaptation of a classifier trained on class-balanced samples to the part
// proportions of the mesh it labels. Training draws the same number of
// samples of every part, so the network's probabilities assume every part
// equally likely, while on a body the torso holds a third of the vertices
// and a hand a twentieth. Bayes' rule with the mesh's own prior corrects
// that: p(c | x) is multiplied by pi_c and renormalized. The prior is
// estimated on the mesh itself, as the mean of the uncorrected probabilities
// over its vertices (one step of Saerens et al.'s EM for a shifted prior),
// so it follows the mesh's tessellation and proportions, and needs nothing
// stored with the model. The exponent tempers the step: p(c | x) pi_c^t, with
// 0 the classifier as it is and 1 the full Bayes correction.

#include "host/mesh/class_probabilities.hpp"

namespace patchseg {

// probabilities  rows summing to 1; corrected in place
// exponent       t >= 0; 0 leaves them as they are
// Throws patchseg::Error when t < 0.
void adapt_class_prior(VertexProbabilities& probabilities, double exponent);

}  // namespace patchseg
