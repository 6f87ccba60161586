#pragma once
// The global refinement after the patch network (docs/METHOD.md, "The global
// refinement"): a trained DiffusionNet (nn/models/diffusion_net.hpp) reads a
// body's class probabilities with its descriptors and eigenbasis
// (pipeline/refiner_inputs.hpp) and gives new probabilities for every vertex,
// seeing the whole surface at once where the patch network sees a patch.

#include <memory>
#include <string>

#include "host/mesh/class_probabilities.hpp"
#include "host/mesh/triangle_mesh.hpp"
#include "nn/diffusion_net_checkpoint.hpp"
#include "nn/models/diffusion_net.hpp"
#include "pipeline/refiner_inputs.hpp"

namespace patchseg::pipeline {

// A body's inputs on the device, as the network takes them.
struct DeviceRefinerInputs {
  DeviceRefinerInputs(cl::DeviceContext& context, const RefinerInputs& inputs);
  nn::Tensor features, basis, eigenvalues, mass;  // V x F, V x E, E, V
};

// The refiner inputs of a checkpoint ("inputs" of its training state);
// InputError naming `path` when they are missing or do not match the model's
// input features.
RefinerInputOptions refiner_inputs_of(const nn::DiffusionNetCheckpoint& checkpoint, const std::string& path);

// Throws InputError naming `path` when there is no such file (before a
// device is opened or a mesh read).
void check_refiner_file(const std::string& path);

class Refiner {
 public:
  // Reads a refiner checkpoint (`patchseg refine train --out`); InputError
  // naming the file when it is missing, damaged or not a refiner.
  Refiner(cl::DeviceContext& context, const std::string& path);
  ~Refiner();

  // The refined probabilities of every vertex of `body` (a body mesh) from
  // the patch network's (body.num_vertices() rows of the refiner's classes).
  VertexProbabilities refine(const TriangleMesh& body, const VertexProbabilities& probabilities);
  int classes() const { return inputs_.classes; }

 private:
  cl::DeviceContext* context_;
  RefinerInputOptions inputs_;
  std::unique_ptr<nn::DiffusionNet> model_;
};

}  // namespace patchseg::pipeline
