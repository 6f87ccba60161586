#pragma once
// Segmentation of one mesh by a trained model (or the mean of several): the
// mesh's inputs are computed with the preprocess options stored in the
// model's checkpoint,
// the grids of a chunk of vertices at a time (so memory stays bounded on
// large meshes), each chunk rasterized on the device and classified; the
// face labels come from a vote of their vertices (host/eval/face_vote.hpp).

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "host/core/stage_timings.hpp"
#include "host/eval/face_vote.hpp"
#include "host/eval/part_graph.hpp"
#include "host/grid_maps/cl_grid_cells.hpp"
#include "host/mesh/triangle_mesh.hpp"
#include "nn/models/network.hpp"
#include "nn/predict.hpp"
#include "pipeline/body_mesh.hpp"
#include "pipeline/mesh_inputs.hpp"
#include "pipeline/refiner.hpp"

namespace patchseg::pipeline {

// Where a chunk's grid cells are found once its patches are mapped on the
// host: by the host rasterizer, or by ClGridCells on the OpenCL device
// (host/grid_maps/cl_grid_cells.hpp; bit-equal, and slower on PoCL's CPU
// device).
enum class GridCellsOn { kHost, kDevice };
std::string to_string(GridCellsOn where);
GridCellsOn parse_grid_cells_on(const std::string& name);  // "host" or "device"

struct SegmentOptions {
  // Most bytes of grid maps held at once; vertices are processed in chunks
  // of at most this much (at R = 32 a vertex's grid maps take 24 KiB, so the
  // default 1 GiB is about 43,000 vertices per chunk).
  std::size_t max_grid_bytes = std::size_t{1} << 30;
  int inference_chunk = nn::kDefaultInferenceChunk;  // grids per forward pass
  GridCellsOn grid_cells = GridCellsOn::kHost;
  // Meshes with more vertices are simplified to this many (quadric edge
  // collapses), classified there, and each vertex takes the probabilities of
  // the simplified vertex it collapsed into; 0 never simplifies. Patch radii
  // grow with the surface (r = sqrt(area / m)), so a patch's vertex count,
  // and the time per vertex, grow with the resolution: simplification keeps
  // time and memory flat from a few thousand vertices to millions.
  int max_vertices = 5000;
  // Further budgets, each classified like max_vertices: the vertex
  // probabilities are the mean over all the budgets (a budget at or above the
  // vertex count, or 0, stands for the mesh itself). Coarser budgets see more
  // of the body in a patch's 32 x 32 cells, finer ones keep the boundaries.
  std::vector<int> more_max_vertices;
  // Iterations of probability smoothing over the classified mesh's edges
  // before the labels are taken (host/eval/probability_smoothing.hpp); 0 is
  // the paper's plain per-vertex argmax. 2 was best on the validation split
  // (docs/METHOD.md, "Probability smoothing").
  int smoothing_iterations = 2;
  // Exponent of the class-prior adaptation applied to the vertex
  // probabilities before the smoothing (host/eval/class_prior_adaptation.hpp):
  // the network was trained on class-balanced samples, and each mesh's own
  // part proportions, estimated from its probabilities, reweight them; 0
  // keeps the network's. Off by default: it gains on the validation split and
  // loses on meshes of a source training never saw (docs/METHOD.md,
  // "Class-prior adaptation").
  double prior_exponent = 0.0;
  // Each grid alone, or averaged with its mirror image (nn/predict.hpp).
  nn::TestTimeMirror mirror = nn::TestTimeMirror::kOff;
  // How the faces get their labels: by the mean probability of their corners
  // (smoothed over face_smoothing_iterations), or by the paper's majority of
  // the corners' labels (with vote's tie-break). The probability vote with 4
  // iterations was best on the validation split (docs/METHOD.md, "Face labels").
  FaceVote face_vote = FaceVote::kProbability;
  int face_smoothing_iterations = 4;
  FaceVoteOptions vote{};
  // With the probability vote: the face labels of least cost on the body's
  // part graph (host/eval/part_graph.hpp), boundaries weighed by these costs
  // (learned by `patchseg dataset --part-boundaries`); none keeps the most
  // probable label of each face.
  std::optional<PartBoundaryCosts> part_boundaries;
  PartGraphLabellingOptions part_graph{};
  // A refiner file (`patchseg refine train`): the global refinement of the
  // classified mesh's probabilities after the smoothing (pipeline/refiner.hpp);
  // empty: none.
  std::string refiner;
  // Which components are the body (pipeline/body_mesh.hpp), and whether what
  // is left out (debris, vertices in no face) takes the labels of the nearest
  // point of the body surface or label 0 (unlabelled).
  BodyOptions body{};
  bool label_left_out = true;
  // Called after each chunk with (grids classified, grids in all): one grid per
  // vertex for each distinct set of model inputs.
  std::function<void(int, int)> on_progress;
  // Where each stage adds its wall-clock time (host/core/stage_timings.hpp);
  // none when null. Must outlive the call.
  StageTimings* timings = nullptr;
};

struct Segmentation {
  VertexProbabilities probabilities;    // per vertex, after the class prior and the smoothing
  VertexData<int> vertex_labels;        // #V body parts 1..8 (0: left unlabelled)
  VertexData<float> vertex_confidence;  // #V probability of the chosen label
  FaceData<int> face_labels;            // #F body parts 1..8, by face_vote (0: left unlabelled)
  BodyCounts body;                      // the body classified, and what was left out of it
  int chunks = 0;                       // vertex chunks used (summed over the models' input sets)
  int classified_vertices = 0;          // vertices of the mesh classified (after any simplification;
                                        // with several budgets, the largest)
};

class Segmenter {
 public:
  // Reads the model checkpoints (InputError naming one that is damaged, of
  // another architecture, carries no preprocess options, or has another
  // class count than the first). With several models the segmentation
  // averages their probabilities (an ensemble); each model sees the inputs it
  // was trained on, computed once for the models that share them.
  Segmenter(cl::DeviceContext& context, const std::vector<std::string>& model_paths);

  // Labels of every vertex and input triangle of a file's mesh: its body
  // (extract_body) is classified, and what was left out of it labelled from
  // the body (carry_to_input). Throws InputError naming the file when it has
  // no body.
  Segmentation segment(const ValidatedMesh& mesh, const SegmentOptions& options = {});
  // Labels of `mesh`, a body: a validated working mesh of significant
  // components, at unit scale; `vote_faces` are the faces that receive labels
  // (e.g. the input file's triangles over the same vertices).
  Segmentation segment(const TriangleMesh& mesh, const Triangles& vote_faces, const SegmentOptions& options = {});

  int classes() const;

 private:
  struct Member {
    std::string path;
    MeshInputOptions input_options;
    std::string input_fingerprint;  // preprocess_fingerprint(input_options)
    std::vector<std::string> channel_names;
    std::unique_ptr<nn::Network> model;
  };
  static Member read_member(cl::DeviceContext& context, const std::string& path);

  // The probabilities of every vertex of `mesh`, in vertex chunks, the mean
  // over the models.
  VertexProbabilities vertex_probabilities(const TriangleMesh& mesh, const SegmentOptions& options, int& chunks);
  // The same after the class-prior adaptation, the smoothing over `mesh` and
  // the refiner, if any: what the labels are taken from.
  VertexProbabilities refined_probabilities(const TriangleMesh& mesh, const SegmentOptions& options, int& chunks);
  // The device grid cells for `grid` (DeviceError naming --raster device when
  // the device cannot find them).
  ClGridCells& device_cells(const GridOptions& grid, StageTimings* timings);

  cl::DeviceContext* context_;
  std::vector<Member> members_;
  std::unique_ptr<Refiner> refiner_;  // options.refiner's, read on first use
  std::string refiner_path_;
  std::unique_ptr<ClGridCells> device_cells_;  // for GridCellsOn::kDevice, made on first use
};

// Throws InputError naming the first of `paths` that does not exist (before a
// device is opened or a mesh read).
void check_model_files(const std::vector<std::string>& paths);

// What a segmentation warns of, one line each: the mesh's validation issues
// (vertices in no face and several components aside: body_warning reports
// what became of them) ...
std::vector<std::string> mesh_warnings(const ValidatedMesh& mesh);
// ... and the parts left out of the body and their labels, or that the body
// is several components segmented together; empty when neither.
std::string body_warning(const BodyCounts& body, bool label_left_out);

}  // namespace patchseg::pipeline
