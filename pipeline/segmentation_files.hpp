#pragma once
// The files `patchseg segment` writes for one mesh:
//   OUT.ply             the input's vertices and triangles with a colour and
//                       the label (1..8) per vertex and face, and the vertex
//                       confidences
//   OUT.vertex.txt, OUT.face.txt, OUT.confidence.txt
//                       one line per vertex / face (the prediction format
//                       `patchseg evaluate --pred` reads)
//   OUT.png             the coloured mesh from the front and the back
//   OUT.probabilities.npy  with the option: the class probabilities per vertex
// Each is written atomically.

#include <string>

#include "host/mesh/mesh_validation.hpp"
#include "pipeline/segmenter.hpp"

namespace patchseg::pipeline {

struct SegmentationFileOptions {
  bool picture = true;   // write OUT.png
  int image_size = 512;  // pixels per view
  bool page = false;     // write OUT.html, the result page (pipeline/result_page.hpp)
  // Write OUT.probabilities.npy: #V x classes float32, the probabilities the
  // labels were taken from (what `patchseg refine train --predictions` reads).
  bool probabilities = false;
};

// `out` must end in .ply and its folder exist or be possible to make (no file
// in its way; InputError naming `out` otherwise, checked by
// check_segmentation_output before any work); a missing folder is made.
void check_segmentation_output(const std::string& out);
void write_segmentation_files(const std::string& out, const ValidatedMesh& mesh, const Segmentation& segmentation,
                              const SegmentationFileOptions& options = {});

// OUT.png beside OUT.ply, OUT.vertex.txt, ...: `out` with another extension.
std::string companion_path(const std::string& out, const std::string& extension);

}  // namespace patchseg::pipeline
