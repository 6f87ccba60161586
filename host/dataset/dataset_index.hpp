#pragma once
// Finds the meshes of a segmentation dataset, their split, subset and label
// files, in one of three layouts (docs/DATASETS.md describes them for users):
//
//   kMeshCnn  MeshCNN's release of the human benchmark: train/*.obj, test/*.obj,
//             seg/<stem>.eseg (hard label per edge), sseg/<stem>.seseg (soft).
//   kMaron    The original release of Maron et al. 2017: meshes/<split>/...
//             and segs/<split>/... with one label per face per line; faust, mit
//             and scape share one label file per subset (or per MIT pose).
//   kGeneric  Any folder of meshes with one label file per mesh, one integer
//             per line, per face or per vertex (decided by the line count).
//
// Indexing only looks at file names; check_dataset (dataset_check.hpp) and
// load_labeled_mesh (labeled_mesh.hpp) read the files.

#include <optional>
#include <string>
#include <vector>

namespace patchseg {

enum class DatasetLayout { kMeshCnn, kMaron, kGeneric };
enum class Split { kTrain, kTest };
// What one line of a label file labels. kAuto: a generic file whose kind is
// decided when it is read, by comparing its line count with the mesh's vertex
// and face counts.
enum class LabelKind { kEdge, kFace, kVertex, kAuto };

std::string to_string(DatasetLayout layout);  // "meshcnn", "maron", "generic"
std::string to_string(Split split);           // "train", "test"
std::string to_string(LabelKind kind);        // "edge", "face", "vertex", "auto"
// Inverses of to_string; throw patchseg::Error on an unknown name.
DatasetLayout parse_dataset_layout(const std::string& name);
Split parse_split(const std::string& name);
LabelKind parse_label_kind(const std::string& name);

struct LabelSource {
  LabelKind kind = LabelKind::kAuto;
  std::string path;       // hard labels, one integer 1..8 per line
  std::string soft_path;  // MeshCNN soft labels per edge; empty when absent
  bool shared = false;    // one file for every mesh of a subset (same connectivity)
};

struct DatasetEntry {
  // Unique in the dataset: the mesh path below the split folder, without
  // extension, folders joined by "__" (MeshCNN's naming, e.g.
  // "MIT_animation__meshes_bouncing__meshes__mesh_0000", "shrec__1").
  // Prediction files are named after it (host/eval/prediction_file.hpp).
  std::string name;
  std::string mesh_path;
  Split split = Split::kTrain;
  // mit, faust, scape, adobe, shrec for the human benchmark; otherwise the
  // first folder below the split folder, or the split's name.
  std::string subset;
  LabelSource labels;
};

// A missing, unexpected or inconsistent file.
struct DatasetProblem {
  std::string path;
  std::string problem;
};

struct DatasetIndex {
  std::string root;
  DatasetLayout layout = DatasetLayout::kGeneric;
  // Meshes that have a label file, sorted by split (train first), subset, name.
  std::vector<DatasetEntry> entries;
  // Found from names alone: meshes without label file, label files without
  // mesh, missing soft labels, repeated names.
  std::vector<DatasetProblem> problems;
};

struct DatasetIndexOptions {
  // Layout to read; nullopt detects it (detect_dataset_layout).
  std::optional<DatasetLayout> layout;
  // Generic layout only: force every label file to be per face or per vertex
  // (kFace, kVertex); kAuto decides by line count. Ignored by other layouts.
  LabelKind generic_label_kind = LabelKind::kAuto;
};

// kMeshCnn when `dir` has seg/ holding .eseg files and train/ or test/; kMaron
// when it has meshes/ and segs/; kGeneric when any mesh file lies below it.
// Throws InputError naming `dir` otherwise.
DatasetLayout detect_dataset_layout(const std::string& dir);

// Throws InputError when `dir` does not exist or does not have the folders its
// layout needs; every other problem goes to DatasetIndex::problems.
DatasetIndex index_dataset(const std::string& dir, const DatasetIndexOptions& options = {});

// The label file of one mesh as the generic layout finds it: beside the mesh
// (<stem>.face.txt, .vertex.txt, .txt, .seg, .labels, the first that exists)
// or in a labels/, segs/ or seg/ folder beside it; nullopt when there is none.
std::optional<LabelSource> find_labels_beside(const std::string& mesh_path, LabelKind forced = LabelKind::kAuto);

// The entries of one split ("train", "test", or "all"), in index order.
// Throws InputError naming the dataset when the split has none.
std::vector<DatasetEntry> split_entries(const DatasetIndex& index, const std::string& split);

}  // namespace patchseg
