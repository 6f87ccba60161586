#pragma once
// What the global refinement network (nn/models/diffusion_net.hpp) reads of
// one body: per vertex the patch network's class probabilities and,
// optionally, the shape descriptors (host/descriptors/shape_descriptors.hpp);
// the body's Laplace-Beltrami eigenbasis and mass matrix, scaled to a surface
// of unit area, so that diffusion times mean the same on every body whatever
// its size in the unit frame. docs/METHOD.md, "The global refinement".

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/descriptors/shape_descriptors.hpp"
#include "host/mesh/class_probabilities.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg::pipeline {

struct RefinerInputOptions {
  // Eigenpairs of the diffusion basis (clamped to the vertex count):
  // DiffusionNet's 128; the lowest frequencies carry the long-range context.
  int eigenpairs = 128;
  // Descriptor letters appended to the probabilities (FeatureSet), "" for
  // the probabilities alone; the descriptors' other options are the defaults.
  std::string descriptors = "WCA";
  int classes = 8;
  friend bool operator==(const RefinerInputOptions&, const RefinerInputOptions&) = default;
};

// As stored in a refiner checkpoint's "inputs": {"eigenpairs", "descriptors", "classes"}.
nlohmann::json to_json(const RefinerInputOptions& options);
// Throws patchseg::Error on a missing or mistyped key.
RefinerInputOptions refiner_input_options(const nlohmann::json& j);
// Per-vertex features: classes + the descriptor channels.
int refiner_feature_count(const RefinerInputOptions& options);

struct RefinerInputs {
  int vertices = 0, features = 0, eigenpairs = 0;
  std::vector<float> values;       // vertices x features, row-major: probabilities, then descriptors
  std::vector<float> basis;        // vertices x eigenpairs, row-major, orthonormal under `mass`
  std::vector<float> eigenvalues;  // eigenpairs, increasing, for the unit-area surface
  std::vector<float> mass;         // vertices, the vertex areas of the unit-area surface (sum 1)
};

// The inputs of `body` (a body mesh: pipeline/body_mesh.hpp) with the
// probabilities of its vertices (body.num_vertices() rows of options.classes).
// Throws patchseg::Error on a row or class count mismatch, and what the
// spectrum and the descriptors throw (a degenerate mesh).
RefinerInputs refiner_inputs(const TriangleMesh& body, const VertexProbabilities& probabilities,
                             const RefinerInputOptions& options);

}  // namespace patchseg::pipeline
