#include "pipeline/body_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "host/core/error.hpp"
#include "host/core/message_text.hpp"
#include "host/mesh/closest_surface_point.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_topology.hpp"

namespace patchseg::pipeline {
namespace {

// The unit frame of `vertices`; throws InputError naming `path` when the box
// is a point or too large to measure.
UnitFrame checked_frame(const Positions& positions, const std::vector<int>& vertices, const std::string& path,
                        const char* what) {
  const UnitFrame frame = unit_frame(positions, vertices);
  if (!(frame.half_diagonal > 0))
    throw InputError(path, std::string("the ") + what + " has zero extent (all at one point)");
  if (!frame.measurable()) {
    throw InputError(path, std::string("the ") + what + " is too large to measure (its extent overflows)");
  }
  return frame;
}

double triangle_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

}  // namespace

BodyMesh extract_body(const ValidatedMesh& mesh, const BodyOptions& options) {
  const TriangleMesh& working = mesh.working;
  const int nv = working.num_vertices(), nf = working.num_faces();
  const MeshTopology topology = build_topology(working);

  // Component areas, measured in the unit box of every vertex in a face, so
  // that no unit of length can overflow them.
  std::vector<int> used;
  used.reserve(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v) {
    if (topology.vertex_component[v] >= 0) used.push_back(v);
  }
  if (used.empty()) throw InputError(mesh.path, "has no face");
  const UnitFrame surface = checked_frame(working.vertices, used, mesh.path, "surface");
  std::vector<double> component_area(static_cast<std::size_t>(topology.num_components), 0.0);
  double total_area = 0;
  for (int f = 0; f < nf; ++f) {
    const double area = triangle_area(surface.to_unit(working.vertex(working.faces(f, 0))),
                                      surface.to_unit(working.vertex(working.faces(f, 1))),
                                      surface.to_unit(working.vertex(working.faces(f, 2))));
    component_area[topology.face_component[f]] += area;
    total_area += area;
  }
  // Positive: validation refuses a mesh whose faces all have zero area.
  const double largest = *std::max_element(component_area.begin(), component_area.end());
  std::vector<char> in_body(component_area.size());
  BodyMesh body;
  for (std::size_t c = 0; c < component_area.size(); ++c) {
    in_body[c] = component_area[c] > 0 && component_area[c] >= options.min_component_share * largest;
    if (in_body[c]) {
      ++body.counts.components;
    } else {
      ++body.counts.debris_components;
      body.counts.debris_area_share += component_area[c] / total_area;
    }
  }

  if (body.counts.components > options.max_components) {
    std::ostringstream text;
    text << "has no body: " << body.counts.components << " components of similar size (the largest is "
         << std::setprecision(2) << 100 * largest / total_area << "% of the surface)";
    throw InputError(mesh.path, text.str());
  }
  body.body_vertex = VertexData<int>(static_cast<std::size_t>(nv), -1);
  for (int v = 0; v < nv; ++v) {
    const int c = topology.vertex_component[v];
    if (c < 0) {
      ++body.counts.stray_vertices;
    } else if (in_body[c]) {
      body.body_vertex[v] = static_cast<int>(body.input_vertex.size());
      body.input_vertex.push_back(v);
    }
  }
  const UnitFrame frame = checked_frame(working.vertices, body.input_vertex, mesh.path, "body");
  body.frame = frame;
  body.mesh.vertices.resize(static_cast<Eigen::Index>(body.input_vertex.size()), 3);
  for (std::size_t i = 0; i < body.input_vertex.size(); ++i) {
    body.mesh.vertices.row(static_cast<Eigen::Index>(i)) = frame.to_unit(working.vertex(body.input_vertex[i]));
  }

  // The body's working faces, and the input triangles on body vertices.
  const Triangles& input_faces = mesh.input.faces;
  body.vote_face = FaceData<int>(static_cast<std::size_t>(input_faces.rows()), -1);
  int votes = 0;
  for (Eigen::Index t = 0; t < input_faces.rows(); ++t) {
    if (body.body_vertex[input_faces(t, 0)] >= 0 && body.body_vertex[input_faces(t, 1)] >= 0 &&
        body.body_vertex[input_faces(t, 2)] >= 0)
      body.vote_face[t] = votes++;
  }
  body.vote_faces.resize(votes, 3);
  for (Eigen::Index t = 0; t < input_faces.rows(); ++t) {
    if (body.vote_face[t] < 0) continue;
    for (int k = 0; k < 3; ++k) body.vote_faces(body.vote_face[t], k) = body.body_vertex[input_faces(t, k)];
  }
  int faces = 0;
  for (int f = 0; f < nf; ++f) faces += in_body[topology.face_component[f]] ? 1 : 0;
  body.counts.faces = faces;
  body.counts.vertices = static_cast<int>(body.input_vertex.size());
  body.counts.debris_faces = nf - faces;
  body.mesh.faces.resize(faces, 3);
  body.body_face_vote = FaceData<int>(static_cast<std::size_t>(faces));
  int next = 0;
  for (int f = 0; f < nf; ++f) {
    if (!in_body[topology.face_component[f]]) continue;
    for (int k = 0; k < 3; ++k) body.mesh.faces(next, k) = body.body_vertex[working.faces(f, k)];
    // A working face is an input triangle (perhaps flipped) over the same vertices.
    body.body_face_vote[next] = body.vote_face[mesh.working_to_input_face[f]];
    ++next;
  }
  return body;
}

std::string describe_left_out(const BodyCounts& body, std::string_view fate) {
  if (body.complete()) return "";
  std::ostringstream text;
  if (body.debris_components > 0) {
    text << count_of(static_cast<std::size_t>(body.debris_components), "debris component", "debris components") << " ("
         << count_of(static_cast<std::size_t>(body.debris_faces), "face", "faces") << ", " << std::setprecision(2)
         << 100.0 * body.debris_area_share << "% of the area)";
    if (body.stray_vertices > 0) text << " and ";
  }
  if (body.stray_vertices > 0)
    text << count_of(static_cast<std::size_t>(body.stray_vertices), "vertex", "vertices") << " in no face";
  text << " " << fate;
  text << "; the body is " << count_of(static_cast<std::size_t>(body.components), "component", "components") << " of "
       << count_of(static_cast<std::size_t>(body.faces), "face", "faces");
  return text.str();
}

InputLabels carry_to_input(const ValidatedMesh& mesh, const BodyMesh& body,
                           const VertexProbabilities& body_probabilities, const FaceData<int>& vote_face_labels,
                           bool label_left_out) {
  const int classes = body_probabilities.classes();
  const int nv = mesh.input.num_vertices();
  const Eigen::Index nt = mesh.input.faces.rows();
  InputLabels out{VertexProbabilities(static_cast<std::size_t>(nv), classes),
                  FaceData<int>(static_cast<std::size_t>(nt), 0)};
  for (int v = 0; v < nv; ++v) {
    if (body.body_vertex[v] >= 0) {
      std::copy_n(body_probabilities.row(static_cast<std::size_t>(body.body_vertex[v])), classes,
                  out.probabilities.row(static_cast<std::size_t>(v)));
    }
  }
  for (Eigen::Index t = 0; t < nt; ++t) {
    if (body.vote_face[t] >= 0) out.face_labels[t] = vote_face_labels[body.vote_face[t]];
  }
  if (body.counts.complete() && std::find(body.vote_face.begin(), body.vote_face.end(), -1) == body.vote_face.end()) {
    return out;
  }
  if (!label_left_out) return out;

  const ClosestSurfacePoint surface(body.mesh);
  for (int v = 0; v < nv; ++v) {
    if (body.body_vertex[v] >= 0) continue;
    const SurfacePoint p = surface.nearest(body.frame.to_unit(mesh.input.vertex(v)));
    float* row = out.probabilities.row(static_cast<std::size_t>(v));
    for (int k = 0; k < 3; ++k) {
      const float* corner = body_probabilities.row(static_cast<std::size_t>(body.mesh.faces(p.face, k)));
      const auto weight = static_cast<float>(p.barycentric[k]);
      for (int c = 0; c < classes; ++c) row[c] += weight * corner[c];
    }
  }
  for (Eigen::Index t = 0; t < nt; ++t) {
    if (body.vote_face[t] >= 0) continue;
    // A third of each corner, so that no coordinate overflows.
    const Eigen::Vector3d centroid = mesh.input.vertex(mesh.input.faces(t, 0)) / 3 +
                                     mesh.input.vertex(mesh.input.faces(t, 1)) / 3 +
                                     mesh.input.vertex(mesh.input.faces(t, 2)) / 3;
    out.face_labels[t] = vote_face_labels[body.body_face_vote[surface.nearest(body.frame.to_unit(centroid)).face]];
  }
  return out;
}

}  // namespace patchseg::pipeline
