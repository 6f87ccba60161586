#pragma once
// Predicted labels on disk, one folder per dataset split, one file per mesh
// named after the dataset entry (DatasetEntry::name):
//
//   <name>.vertex.txt      one label 1..8 per vertex and line
//   <name>.face.txt        one label 1..8 per face of the file and line
//   <name>.txt             either; per vertex when the line count is the vertex
//                          count, per face when it is the face count
//   <name>.confidence.txt  optional, one number per vertex: the confidence of
//                          each vertex's predicted label (most-confident tie-break)
//
// The first of .vertex.txt, .face.txt, .txt that exists is read; a
// .face.txt beside a .vertex.txt (as `patchseg segment` writes them) is read
// too, unless a kind is asked for: its labels are then scored as they are,
// and the vertex labels give the vertex accuracy. Asked for a kind, the file
// of that kind is read (.vertex.txt or .face.txt, else .txt).

#include <optional>
#include <string>

#include "host/dataset/dataset_index.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "host/eval/segmentation_score.hpp"

namespace patchseg {

struct PredictionFile {
  std::string path;
  LabelKind kind = LabelKind::kAuto;  // kVertex, kFace, or kAuto for <name>.txt
  std::string confidence_path;        // empty when there is none
  std::string face_path;              // the .face.txt beside a .vertex.txt, or empty
};

// The prediction file of entry `name` in `dir` (of `kind`, unless kAuto), or
// nullopt when there is none.
std::optional<PredictionFile> find_prediction_file(const std::string& dir, const std::string& name,
                                                   LabelKind kind = LabelKind::kAuto);

// Reads `file` as a prediction for `truth`'s mesh. `kind` overrides file.kind
// (and leaves file.face_path unread) unless it is kAuto. Throws InputError
// naming the file when a line is not a label 1..8, or the line count is not
// the vertex (or face) count, or for kAuto matches both.
MeshPrediction read_prediction_file(const PredictionFile& file, const LabeledMesh& truth,
                                    LabelKind kind = LabelKind::kAuto);

// One finite number per line; throws InputError naming the file otherwise.
std::vector<double> read_confidence_file(const std::string& path);

}  // namespace patchseg
