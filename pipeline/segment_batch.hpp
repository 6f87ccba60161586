#pragma once
// Segmenting mesh files with one model (or ensemble) loaded and its kernels
// built once: one file (`patchseg segment MESH -o OUT.ply`) or a batch of
// files and folders (`patchseg segment A.obj folder/ --out-dir DIR`). A batch
// goes on past a file that cannot be segmented and records every mesh in
// DIR/summary.json:
//
//   {"models": [...], "meshes": N, "failed": K, "seconds": S,
//    "results": [{"path": "folder/a.obj", "output": "DIR/a.ply",
//                 "status": "segmented" | "failed", "error": "...",  (failed only)
//                 "vertices": V, "faces": F, "seconds": s,
//                 "area_share": {"head": 0.08, ..., "foot": 0.05}}, ...]}
//
// area_share is the share of the mesh's surface area in the faces of each
// part (with "unlabelled" for faces left label 0, --unlabelled-debris).
// The summary is rewritten atomically after every mesh, so it is whole and
// current when a batch is stopped.

#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "host/cl/device_selection.hpp"
#include "host/dataset/body_part_label.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "pipeline/segmentation_files.hpp"
#include "pipeline/segmenter.hpp"

namespace patchseg::pipeline {

// What became of one mesh file.
struct MeshSegmentationReport {
  std::string path;                                     // the mesh file
  std::string output;                                   // the .ply written (its label files and .png beside it)
  std::string error;                                    // why it failed ("PATH: problem"); empty when segmented
  int vertices = 0, faces = 0;                          // of the file (faces: its triangles)
  double seconds = 0;                                   // reading, segmenting and writing it
  int body_vertices = 0;                                // of the body (pipeline/body_mesh.hpp)
  int classified_vertices = 0;                          // of the body after any simplification
  int chunks = 0;                                       // vertex chunks (pipeline/segmenter.hpp)
  std::array<int, kNumBodyParts> part_faces{};          // faces of each part, by body_part_slot
  std::array<double, kNumBodyParts> part_area_share{};  // share of the surface area per part
  double unlabelled_area_share = 0;                     // faces left label 0
  bool segmented() const { return error.empty(); }
};

// Segments `mesh` and writes its files to `out` (pipeline/segmentation_files.hpp,
// and the result page with files.page); `on_warning` hears what the body left
// out, or that it has several components.
MeshSegmentationReport segment_mesh(Segmenter& segmenter, const ValidatedMesh& mesh, const std::string& out,
                                    const SegmentOptions& options, const SegmentationFileOptions& files,
                                    const std::function<void(const std::string&)>& on_warning = {});

struct SegmentBatchOptions {
  // Mesh files and folders; folders are searched, subfolders included, for
  // the files segment reads (.obj .off .ply .stl, any case), in name order.
  std::vector<std::string> inputs;
  std::string out_dir;              // made when missing; holds the outputs and summary.json
  std::vector<std::string> models;  // averaged when several
  cl::DeviceOptions device;
  SegmentOptions segment;  // its on_progress hears each mesh's grids
  SegmentationFileOptions files;
};

struct SegmentBatchCallbacks {
  std::function<void(int meshes)> on_start;                    // the meshes found, before the first
  std::function<void(const MeshSegmentationReport&)> on_mesh;  // after each mesh, segmented or failed
  std::function<void(const std::string& message)> on_warning;  // a mesh's repairs and left-out parts
};

struct SegmentBatch {
  std::vector<MeshSegmentationReport> meshes;  // in input order
  int failed = 0;
  std::string summary_path;  // out_dir/summary.json
  double seconds = 0;
};

// The mesh files of `inputs` and the output each gets in `out_dir`: a file
// given by itself is written as out_dir/<stem>.ply, one found in a folder as
// out_dir/<its path inside the folder, without extension>.ply; outputs that
// would coincide take the source's extension into their name (a.obj and a.ply
// become a_obj.ply and a_ply.ply). Throws InputError naming an input that does
// not exist, a file segment cannot read, or a folder without mesh files.
std::vector<std::pair<std::string, std::string>> batch_outputs(const std::vector<std::string>& inputs,
                                                               const std::string& out_dir);

// Segments every mesh: a mesh that cannot be read or segmented (InputError,
// a degenerate mesh, memory) is recorded with its message and the batch goes
// on. Throws InputError before any work for missing models, inputs or an
// unusable out_dir, and DeviceError (after writing the summary) when the
// device fails, which would fail every mesh after it.
SegmentBatch segment_batch(const SegmentBatchOptions& options, const SegmentBatchCallbacks& callbacks = {});

}  // namespace patchseg::pipeline
