#include "host/eval/prediction_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "host/core/error.hpp"
#include "host/core/message_text.hpp"
#include "host/dataset/label_file.hpp"

namespace patchseg {

std::optional<PredictionFile> find_prediction_file(const std::string& dir, const std::string& name, LabelKind wanted) {
  namespace fs = std::filesystem;
  const fs::path base(dir);
  PredictionFile file;
  const fs::path confidence = base / (name + ".confidence.txt");
  std::error_code ec;
  if (fs::is_regular_file(confidence, ec)) file.confidence_path = confidence.string();
  for (const auto& [suffix, kind] : {std::pair{".vertex.txt", LabelKind::kVertex},
                                     std::pair{".face.txt", LabelKind::kFace}, std::pair{".txt", LabelKind::kAuto}}) {
    if (wanted != LabelKind::kAuto && kind != LabelKind::kAuto && kind != wanted) continue;
    const fs::path path = base / (name + suffix);
    if (fs::is_regular_file(path, ec)) {
      file.path = path.string();
      file.kind = kind;
      const fs::path faces = base / (name + ".face.txt");
      if (kind == LabelKind::kVertex && fs::is_regular_file(faces, ec)) file.face_path = faces.string();
      return file;
    }
  }
  return std::nullopt;
}

std::vector<double> read_confidence_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open confidence file");
  std::vector<double> values;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(line, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || line.find_first_not_of(" \t\r", used) != std::string::npos || !std::isfinite(value))
      throw InputError(path, "line " + std::to_string(number) + ": '" + printable(line) + "' is not a number");
    values.push_back(value);
  }
  return values;
}

namespace {

std::string counts_of(const LabeledMesh& truth) {
  return truth.entry.mesh_path + " has " + std::to_string(truth.mesh.input.num_vertices()) + " vertices and " +
         std::to_string(truth.num_file_faces) + " faces";
}

// Labels of the triangles the file's faces were split into, from one label
// per face of the file (`path` read into `labels`) or one per triangle (what
// `patchseg segment` writes beside its triangulated PLY).
FaceData<int> triangle_labels(const std::vector<int>& labels, const std::string& path, const LabeledMesh& truth) {
  const auto triangles = static_cast<std::size_t>(truth.mesh.input.num_faces());
  if (labels.size() == triangles) return FaceData<int>(labels);
  if (labels.size() != static_cast<std::size_t>(truth.num_file_faces))
    throw InputError(path, std::to_string(labels.size()) + " predicted labels (per face), but " + counts_of(truth) +
                               " (" + std::to_string(triangles) + " triangles)");
  FaceData<int> faces(triangles);
  for (std::size_t t = 0; t < faces.size(); ++t)
    faces[t] = labels[static_cast<std::size_t>(truth.mesh.input_face_polygon[t])];
  return faces;
}

}  // namespace

MeshPrediction read_prediction_file(const PredictionFile& file, const LabeledMesh& truth, LabelKind kind) {
  const bool read_face_file = kind == LabelKind::kAuto && !file.face_path.empty();
  if (kind == LabelKind::kAuto) kind = file.kind;
  const std::vector<int> labels = read_label_file(file.path);
  const std::size_t nv = static_cast<std::size_t>(truth.mesh.input.num_vertices());
  const std::size_t nfaces = static_cast<std::size_t>(truth.num_file_faces);
  const std::string counts = counts_of(truth);
  const std::string got = std::to_string(labels.size()) + " predicted labels";
  if (kind == LabelKind::kAuto) {
    const bool vertices = labels.size() == nv;
    const bool faces = labels.size() == nfaces;
    if (vertices && faces)
      throw InputError(file.path, got + " match both the vertex and the face count of " + truth.entry.mesh_path +
                                      "; name the file .vertex.txt or .face.txt, or pass --pred-kind");
    if (!vertices && !faces) throw InputError(file.path, got + ", but " + counts);
    kind = vertices ? LabelKind::kVertex : LabelKind::kFace;
  }
  MeshPrediction prediction;
  if (kind == LabelKind::kVertex) {
    if (labels.size() != nv) throw InputError(file.path, got + " (per vertex), but " + counts);
    prediction.vertex_labels = VertexData<int>(labels);
    if (!file.confidence_path.empty()) {
      std::vector<double> confidence = read_confidence_file(file.confidence_path);
      if (confidence.size() != nv)
        throw InputError(file.confidence_path, std::to_string(confidence.size()) + " confidences, but " + counts);
      prediction.vertex_confidence = VertexData<double>(std::move(confidence));
    }
  } else if (kind == LabelKind::kFace) {
    prediction.face_labels = triangle_labels(labels, file.path, truth);
  } else {
    throw Error("predictions are per vertex or per face, not per " + to_string(kind));
  }
  if (read_face_file) prediction.face_labels = triangle_labels(read_label_file(file.face_path), file.face_path, truth);
  return prediction;
}

}  // namespace patchseg
