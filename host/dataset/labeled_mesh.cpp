#include "host/dataset/labeled_mesh.hpp"

#include "host/core/error.hpp"
#include "host/mesh/mesh_reader.hpp"
#include "host/mesh/mesh_topology.hpp"

namespace patchseg {
namespace {

std::string count_text(std::size_t n, const char* what) { return std::to_string(n) + " " + what; }

FaceData<int> per_input_triangle(const ValidatedMesh& mesh, const std::vector<int>& polygon_labels) {
  FaceData<int> labels(static_cast<std::size_t>(mesh.input.num_faces()));
  for (std::size_t t = 0; t < labels.size(); ++t)
    labels[t] = polygon_labels[static_cast<std::size_t>(mesh.input_face_polygon[t])];
  return labels;
}

}  // namespace

LabeledMesh load_labeled_mesh(const DatasetEntry& entry, const LabelTransferOptions& options) {
  LabeledMesh out;
  out.entry = entry;
  const PolygonSoup soup = read_polygon_soup(entry.mesh_path);
  out.mesh = validate_mesh(soup, entry.mesh_path);
  const TriangleMesh& mesh = out.mesh.input;
  const std::size_t nv = static_cast<std::size_t>(mesh.num_vertices());
  const std::size_t npolygons = soup.polygons.size();
  out.num_file_faces = static_cast<int>(npolygons);
  const std::string& path = entry.labels.path;
  const std::vector<int> labels = read_label_file(path, options.allow_unlabelled);
  const std::string mesh_counts =
      entry.mesh_path + " has " + count_text(nv, "vertices") + " and " + count_text(npolygons, "faces");

  LabelKind kind = entry.labels.kind;
  if (kind == LabelKind::kAuto) {
    const bool vertices = labels.size() == nv;
    const bool faces = labels.size() == npolygons;
    if (vertices && faces)
      throw InputError(path, count_text(labels.size(), "labels") + " match both the vertex and the face count of " +
                                 entry.mesh_path + "; say which they are with --labels face or --labels vertex");
    if (!vertices && !faces) throw InputError(path, count_text(labels.size(), "labels") + ", but " + mesh_counts);
    kind = vertices ? LabelKind::kVertex : LabelKind::kFace;
  }
  out.source_kind = kind;
  if (kind != LabelKind::kFace)
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (labels[i] == kUnlabelled)
        throw InputError(path, "line " + std::to_string(i + 1) + ": label 0 (unlabelled) is for face label files only");

  switch (kind) {
    case LabelKind::kEdge: {
      const MeshTopology topology = build_topology(mesh);
      const auto ne = static_cast<std::size_t>(topology.num_edges());
      if (labels.size() != ne)
        throw InputError(path, count_text(labels.size(), "edge labels") + ", but " + entry.mesh_path + " has " +
                                   count_text(ne, "edges"));
      const EdgeData<int> edge_labels(labels);
      EdgeData<SoftLabel> edge_scores;
      if (!entry.labels.soft_path.empty()) {
        edge_scores = EdgeData<SoftLabel>(read_soft_label_file(entry.labels.soft_path));
        if (edge_scores.size() != ne)
          throw InputError(entry.labels.soft_path, count_text(edge_scores.size(), "soft edge labels") + ", but " +
                                                       entry.mesh_path + " has " + count_text(ne, "edges"));
      }
      out.face_labels = face_labels_from_edge_labels(mesh, topology, edge_labels, edge_scores);
      out.vertex_labels = vertex_labels_from_edge_labels(mesh, topology, edge_labels, edge_scores, options.vertex_rule);
      break;
    }
    case LabelKind::kFace:
      if (labels.size() != npolygons)
        throw InputError(path, count_text(labels.size(), "face labels") + ", but " + mesh_counts);
      out.face_labels = per_input_triangle(out.mesh, labels);
      out.vertex_labels = vertex_labels_from_face_labels(mesh, out.face_labels);
      break;
    case LabelKind::kVertex:
      if (labels.size() != nv)
        throw InputError(path, count_text(labels.size(), "vertex labels") + ", but " + mesh_counts);
      out.vertex_labels = VertexData<int>(labels);
      out.face_labels = face_labels_from_vertex_labels(mesh, out.vertex_labels);
      break;
    case LabelKind::kAuto:
      break;
  }
  return out;
}

}  // namespace patchseg
