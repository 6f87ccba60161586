#pragma once
// The result page: one self-contained HTML file that shows segmented meshes
// in an interactive 3D view coloured by part (the colours of the segment PNG)
// or by confidence, a legend of the parts with their area shares, and the
// accuracy (host/eval/segmentation_score.hpp) where ground truth is known.
// three.js and its OrbitControls are inlined, from Debian's libjs-three
// (r111), so the page works offline and from file://.
//
// The page's data is one JSON script element, id "patchseg-data":
//   parts              [{label, name, color: [r, g, b]}]: labels 1..8, then 0 (unlabelled)
//   confidence_colors  [[r, g, b]] viridis at 0, 1/63, ..., 1 (confidence 0..1)
//   run                [[key, value]]: facts of the run, shown above the view
//   meshes             [{name, path, vertices, faces,
//                        positions    base64 of #V x 3 little-endian Float32, the
//                                     mesh in its unit frame (centre 0, diagonal 1)
//                        indices      base64 of #F x 3 little-endian Uint16
//                                     (index_bytes 2, #V <= 65536) or Uint32 (4)
//                        face_labels  base64 of #F Uint8, 0..8
//                        confidence   base64 of #V little-endian Float32
//                        area_share   [share of the area per entry of parts]
//                        view         {direction, up}: the PNG's front view
//                        score        null, or {truth, area_accuracy, face_accuracy,
//                                     vertex_accuracy, iou: [8], mean_iou} (null for NaN)}]
//   summary            null, or {meshes, area_accuracy, face_accuracy,
//                      vertex_accuracy, iou, mean_iou} over the scored meshes
//   notes              [text]: results not scored and why

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "host/dataset/labeled_mesh.hpp"
#include "host/eval/segmentation_score.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "pipeline/segmenter.hpp"

namespace patchseg::pipeline {

// Where Debian's libjs-three puts three.js (apt-get install libjs-three).
inline constexpr const char* kDebianThreeJsDir = "/usr/share/javascript/three";

// One mesh's segmentation as the page shows it.
struct SegmentResult {
  std::string name;                     // shown, and matched with a dataset's entry names
  std::string path;                     // the result's .ply (pipeline/segmentation_files.hpp)
  std::string input;                    // the mesh segmented, when known: ground truth may lie beside it
  TriangleMesh mesh;                    // #V vertices, #F triangles, in the file's units
  FaceData<int> face_labels;            // #F labels 1..8, 0 unlabelled
  VertexData<int> vertex_labels;        // #V labels 1..8, 0 unlabelled
  VertexData<float> vertex_confidence;  // #V probability of the chosen label, 0..1
};

// The result as `segment` holds it before the page: `input` the mesh file,
// `out` the .ply written.
SegmentResult segment_result(const std::string& input, const std::string& out, const ValidatedMesh& mesh,
                             const Segmentation& segmentation);

// Segment outputs found on disk, with the facts of their run.
struct SegmentResultSet {
  std::vector<SegmentResult> results;                    // sorted by name
  std::vector<std::pair<std::string, std::string>> run;  // summary.json's top-level numbers, strings, booleans
  std::vector<std::string> notes;                        // .ply files that are no segment output
};

// Reads segment outputs: each path is an OUT.ply (with OUT.face.txt,
// OUT.vertex.txt and OUT.confidence.txt beside it) or a folder, whose .ply
// files with a .face.txt beside them are read (the others are noted) and
// whose summary.json, when present, gives the run's facts and each result's
// input: a JSON object anywhere in it with a string naming a result's .ply
// and another naming an existing mesh file. Throws InputError naming the file
// for a missing or malformed one, a label count that is not the mesh's, or a
// folder without any segment output.
SegmentResultSet read_segment_results(const std::vector<std::string>& paths);

struct ResultPageOptions {
  std::string title = "PatchSeg segmentation";
  // three.js r111: build/three.min.js and examples/js/controls/OrbitControls.js below it.
  std::string three_js_dir = kDebianThreeJsDir;
  // Ground truth from a dataset (docs/DATASETS.md): a result is scored against
  // the entry of its name (or, failing that, of the one mesh file of its
  // stem), in `split` (train, test or all), read as `patchseg evaluate` reads
  // it (pipeline/evaluation.hpp). Results without an entry are noted.
  std::string dataset;
  std::string split = "all";
  std::string layout = "auto";
  std::string labels = "auto";  // generic layout: label files per face, vertex or auto
  std::string vertex_rule = to_string(LabelTransferOptions{}.vertex_rule);  // MeshCNN layout: edges -> vertices
  // Without a dataset: a label file beside a result's input mesh, as the
  // generic layout finds it (host/dataset/dataset_index.hpp,
  // find_labels_beside), unless it is one the segment wrote.
  bool truth_beside_inputs = true;
  std::vector<std::pair<std::string, std::string>> run;  // shown above the view
};

struct ResultPage {
  std::string html;
  int meshes = 0;
  std::optional<DatasetScore> summary;  // over the scored meshes, when any
  std::vector<std::string> notes;       // results not scored, and why
};

// Throws InputError naming the file when three.js is not in
// options.three_js_dir (install libjs-three: scripts/setup.sh).
void check_result_page_scripts(const ResultPageOptions& options);

// The page of `results` (at least one). Throws InputError for three.js
// missing, a dataset that cannot be read or has no mesh of any result's name,
// and Error for an empty `results`. A result that cannot be scored (another
// mesh under the name, unlabelled faces) is noted.
ResultPage build_result_page(const std::vector<SegmentResult>& results, const ResultPageOptions& options = {});

// build_result_page, written to `out` atomically.
ResultPage write_result_page(const std::string& out, const std::vector<SegmentResult>& results,
                             const ResultPageOptions& options = {});

}  // namespace patchseg::pipeline
