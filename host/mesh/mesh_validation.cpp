#include "host/mesh/mesh_validation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <new>
#include <queue>
#include <set>
#include <sstream>
#include <string_view>

#include "host/core/disjoint_sets.hpp"
#include "host/core/error.hpp"
#include "host/core/message_text.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_topology.hpp"

namespace patchseg {
namespace {

// A face counts as zero-area below this fraction of the squared bounding-box diagonal.
constexpr double kZeroAreaRelative = 1e-14;
// How many element indices an issue's detail names.
constexpr int kNamedElements = 5;

class IssueCollector {
 public:
  // `singular` and `plural` name the elements: "vertex", "vertices".
  void add(MeshProblem problem, Severity severity, const std::vector<int>& elements, std::string_view singular,
           std::string_view plural, const std::string& note = "") {
    if (elements.empty()) return;
    std::ostringstream detail;
    detail << count_of(elements.size(), singular, plural);
    detail << " (";
    for (std::size_t i = 0; i < elements.size() && i < kNamedElements; ++i) detail << (i ? ", " : "") << elements[i];
    if (elements.size() > kNamedElements) detail << ", ...";
    detail << ")";
    if (!note.empty()) detail << ": " << note;
    issues_.push_back({problem, severity, static_cast<int>(elements.size()), detail.str()});
  }
  void add_count(MeshProblem problem, Severity severity, int count, const std::string& detail) {
    if (count > 0) issues_.push_back({problem, severity, count, detail});
  }
  std::vector<MeshIssue>& issues() { return issues_; }

 private:
  std::vector<MeshIssue> issues_;
};

void throw_if_fatal(const std::vector<MeshIssue>& issues, const std::string& path) {
  std::ostringstream message;
  int fatal = 0;
  for (const auto& issue : issues) {
    if (issue.severity != Severity::kFatal) continue;
    message << (fatal++ ? "; " : "") << to_string(issue.problem) << ": " << issue.detail;
  }
  if (fatal) throw InputError(path, message.str());
}

TriangleMesh make_mesh(const Positions& vertices, const std::vector<std::array<int, 3>>& faces) {
  TriangleMesh mesh;
  mesh.vertices = vertices;
  mesh.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) mesh.faces(f, k) = faces[f][k];
  return mesh;
}

// True when face f walks the directed edge a -> b.
bool walks(const TriangleMesh& mesh, int f, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (mesh.faces(f, k) == a && mesh.faces(f, (k + 1) % 3) == b) return true;
  return false;
}

void flip(TriangleMesh& mesh, int f) { std::swap(mesh.faces(f, 1), mesh.faces(f, 2)); }

// Makes neighbouring faces agree through every manifold edge, breadth first
// from the lowest face of each component; returns the faces it flipped
// (the smaller side of each component, so the count says how many disagreed).
std::vector<int> make_orientation_consistent(TriangleMesh& mesh, const MeshTopology& topo, bool& orientable) {
  const int nf = mesh.num_faces();
  std::vector<int> side(nf, -1);  // 0: kept, 1: flipped relative to the seed
  std::vector<std::vector<int>> component_faces(topo.num_components);
  orientable = true;
  for (int seed = 0; seed < nf; ++seed) {
    if (side[seed] >= 0) continue;
    side[seed] = 0;
    std::queue<int> queue;
    queue.push(seed);
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      component_faces[topo.face_component[f]].push_back(f);
      for (int k = 0; k < 3; ++k) {
        const int e = topo.face_edges(f, k);
        if (topo.edge_faces.row_size(e) != 2) continue;
        const int* pair = topo.edge_faces.row_begin(e);
        const int g = pair[0] == f ? pair[1] : pair[0];
        const int a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
        // Agreeing neighbours walk the shared edge in opposite directions.
        const bool same_as_f = walks(mesh, g, b, a);
        const int wanted = same_as_f ? side[f] : 1 - side[f];
        if (side[g] < 0) {
          side[g] = wanted;
          queue.push(g);
        } else if (side[g] != wanted) {
          orientable = false;
        }
      }
    }
  }
  std::vector<int> flipped;
  for (const auto& faces : component_faces) {
    int ones = 0;
    for (int f : faces) ones += side[f];
    const int minority = 2 * ones > static_cast<int>(faces.size()) ? 0 : 1;
    for (int f : faces) {
      if (side[f] != minority) continue;
      flip(mesh, f);
      flipped.push_back(f);
    }
  }
  std::sort(flipped.begin(), flipped.end());
  return flipped;
}

// A component is inverted when the volume its faces enclose is negative by
// more than this fraction of the cubed bounding-box diagonal of the mesh's
// faces; flat or nearly flat open pieces have no inside and are left as they are.
constexpr double kInvertedVolumeRelative = 1e-6;

// Flips every component whose enclosed signed volume is clearly negative;
// `mesh` is measured in a unit frame (diagonal 1), which sets the threshold.
std::vector<int> orient_outward(TriangleMesh& mesh, const MeshTopology& topo) {
  const double threshold = -kInvertedVolumeRelative;
  // The faces of each component, gathered in one pass (time linear in the
  // mesh for any number of components).
  std::vector<std::vector<int>> faces(static_cast<std::size_t>(topo.num_components));
  for (int f = 0; f < mesh.num_faces(); ++f) faces[topo.face_component[f]].push_back(f);
  std::vector<int> inverted;
  for (int c = 0; c < topo.num_components; ++c) {
    if (signed_volume(mesh, faces[c]) >= threshold) continue;
    for (int f : faces[c]) flip(mesh, f);
    inverted.push_back(c);
  }
  return inverted;
}

// A vertex is non-manifold when its faces form more than one fan (faces joined
// through edges that contain the vertex).
std::vector<int> non_manifold_vertices(const TriangleMesh& mesh, const MeshTopology& topo) {
  std::vector<int> result;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const int count = topo.vertex_faces.row_size(v);
    if (count == 0) continue;
    const int* faces = topo.vertex_faces.row_begin(v);
    DisjointSets fans_of_v(count);
    for (int i = 0; i < count; ++i) {
      for (int k = 0; k < 3; ++k) {
        const int e = topo.face_edges(faces[i], k);
        if (topo.edges(e, 0) != v && topo.edges(e, 1) != v) continue;
        for (const int* g = topo.edge_faces.row_begin(e); g != topo.edge_faces.row_end(e); ++g) {
          const int j = static_cast<int>(std::lower_bound(faces, faces + count, *g) - faces);
          fans_of_v.unite(i, j);
        }
      }
    }
    int fans = 0;
    for (int i = 0; i < count; ++i) fans += fans_of_v.is_root(i);
    if (fans > 1) result.push_back(v);
  }
  return result;
}

}  // namespace

bool ValidatedMesh::has(MeshProblem problem) const {
  return std::any_of(issues.begin(), issues.end(), [&](const MeshIssue& i) { return i.problem == problem; });
}

std::string describe(const MeshIssue& issue) {
  return to_string(issue.severity) + ": " + to_string(issue.problem) + ": " + issue.detail;
}

std::string to_string(MeshProblem problem) {
  switch (problem) {
    case MeshProblem::kEmpty:
      return "empty mesh";
    case MeshProblem::kNonFiniteCoordinate:
      return "NaN or Inf coordinates";
    case MeshProblem::kIndexOutOfRange:
      return "face index out of range";
    case MeshProblem::kPolygonTriangulated:
      return "polygons triangulated";
    case MeshProblem::kRepeatedVertexInFace:
      return "faces with a repeated vertex";
    case MeshProblem::kZeroAreaFace:
      return "zero-area faces";
    case MeshProblem::kDuplicateFace:
      return "duplicate faces";
    case MeshProblem::kNonManifoldEdge:
      return "non-manifold edges";
    case MeshProblem::kNonManifoldVertex:
      return "non-manifold vertices";
    case MeshProblem::kIsolatedVertex:
      return "isolated vertices";
    case MeshProblem::kSeveralComponents:
      return "several connected components";
    case MeshProblem::kOpenBoundary:
      return "open boundary";
    case MeshProblem::kInconsistentOrientation:
      return "inconsistent face orientation";
    case MeshProblem::kInvertedOrientation:
      return "inverted orientation";
  }
  return "unknown problem";
}

std::string to_string(Severity severity) {
  switch (severity) {
    case Severity::kFatal:
      return "fatal";
    case Severity::kRepaired:
      return "repaired";
    case Severity::kWarning:
      return "warning";
  }
  return "unknown";
}

ValidatedMesh validate_mesh(const PolygonSoup& soup, const std::string& path) {
  ValidatedMesh out;
  out.path = path;
  IssueCollector issues;
  const int nv = static_cast<int>(soup.points.size());

  if (soup.points.empty() || soup.polygons.empty()) {
    issues.add_count(MeshProblem::kEmpty, Severity::kFatal, 1,
                     count_of(nv, "vertex", "vertices") + " and " + count_of(soup.polygons.size(), "face", "faces"));
    throw_if_fatal(issues.issues(), path);
  }
  std::vector<int> non_finite, out_of_range, short_polygons;
  for (int v = 0; v < nv; ++v)
    if (!soup.points[v].allFinite()) non_finite.push_back(v);
  for (int p = 0; p < static_cast<int>(soup.polygons.size()); ++p) {
    const auto& polygon = soup.polygons[p];
    if (std::any_of(polygon.begin(), polygon.end(), [nv](int i) { return i < 0 || i >= nv; }))
      out_of_range.push_back(p);
  }
  issues.add(MeshProblem::kNonFiniteCoordinate, Severity::kFatal, non_finite, "vertex", "vertices");
  issues.add(MeshProblem::kIndexOutOfRange, Severity::kFatal, out_of_range, "face", "faces",
             "the file has " + count_of(nv, "vertex", "vertices"));
  throw_if_fatal(issues.issues(), path);

  // Input triangles: polygons fan-split from their first corner.
  Positions vertices(nv, 3);
  for (int v = 0; v < nv; ++v) vertices.row(v) = soup.points[v].transpose();
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> triangle_polygon, split_polygons;
  for (int p = 0; p < static_cast<int>(soup.polygons.size()); ++p) {
    const auto& polygon = soup.polygons[p];
    if (polygon.size() < 3) {
      short_polygons.push_back(p);
      continue;
    }
    if (polygon.size() > 3) split_polygons.push_back(p);
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
      triangle_polygon.push_back(p);
    }
  }
  issues.add(MeshProblem::kPolygonTriangulated, Severity::kRepaired, split_polygons, "face", "faces",
             "split into triangles from their first corner");
  if (triangles.empty()) {
    issues.add_count(MeshProblem::kEmpty, Severity::kFatal, 1, "no face has three or more corners");
    throw_if_fatal(issues.issues(), path);
  }
  out.input = make_mesh(vertices, triangles);
  out.input_face_polygon = FaceData<int>(std::move(triangle_polygon));

  // Areas and volumes are measured in the unit frame of the faces' vertices:
  // vertices in no face (stray points) cannot change a threshold, and no unit
  // of length can overflow or underflow one.
  std::vector<char> in_face(static_cast<std::size_t>(nv), 0);
  for (const auto& t : triangles)
    for (const int v : t) in_face[v] = 1;
  std::vector<int> face_vertices;
  for (int v = 0; v < nv; ++v)
    if (in_face[v]) face_vertices.push_back(v);
  const UnitFrame frame = unit_frame(vertices, face_vertices);
  if (frame.half_diagonal == std::numeric_limits<double>::infinity()) {
    issues.add_count(MeshProblem::kNonFiniteCoordinate, Severity::kFatal, 1,
                     "the coordinates are too large to measure (their extent overflows)");
    throw_if_fatal(issues.issues(), path);
  }
  Positions unit_vertices(nv, 3);
  for (int v = 0; v < nv; ++v) unit_vertices.row(v) = frame.to_unit(vertices.row(v).transpose()).transpose();
  const double zero_area = kZeroAreaRelative;
  const FaceData<double> areas = face_areas(make_mesh(unit_vertices, triangles));

  // Working faces: drop repeated-vertex faces, duplicates and faces past the
  // second on any edge, in file order.
  std::vector<int> repeated = short_polygons, duplicates, zero_area_faces, past_second;
  std::set<std::array<int, 3>> seen_faces;
  std::map<std::pair<int, int>, int> edge_use;
  std::set<std::pair<int, int>> non_manifold_edges;
  std::vector<std::array<int, 3>> working;
  std::vector<int> working_to_input;
  for (int f = 0; f < static_cast<int>(triangles.size()); ++f) {
    const auto& [a, b, c] = triangles[f];
    if (a == b || b == c || c == a) {
      repeated.push_back(f);
      continue;
    }
    if (areas[f] <= zero_area) zero_area_faces.push_back(f);
    std::array<int, 3> key{a, b, c};
    std::sort(key.begin(), key.end());
    if (!seen_faces.insert(key).second) {
      duplicates.push_back(f);
      continue;
    }
    const std::array<std::pair<int, int>, 3> edges{std::minmax(a, b), std::minmax(b, c), std::minmax(c, a)};
    bool over = false;
    for (const auto& e : edges) {
      if (edge_use[e] >= 2) {
        over = true;
        non_manifold_edges.insert(e);
      }
    }
    if (over) {
      past_second.push_back(f);
      continue;
    }
    for (const auto& e : edges) ++edge_use[e];
    working.push_back(triangles[f]);
    working_to_input.push_back(f);
  }
  issues.add(MeshProblem::kRepeatedVertexInFace, Severity::kRepaired, repeated, "face", "faces",
             "dropped from the working mesh");
  issues.add(MeshProblem::kDuplicateFace, Severity::kRepaired, duplicates, "face", "faces",
             "later copies dropped from the working mesh");
  issues.add_count(MeshProblem::kNonManifoldEdge, Severity::kRepaired, static_cast<int>(non_manifold_edges.size()),
                   count_of(non_manifold_edges.size(), "edge", "edges") + " with more than two faces; " +
                       count_of(past_second.size(), "face", "faces") +
                       " past the second dropped from the working mesh");
  issues.add(MeshProblem::kZeroAreaFace, Severity::kWarning, zero_area_faces, "face", "faces", "kept");
  if (working.empty()) {
    issues.add_count(MeshProblem::kEmpty, Severity::kFatal, 1, "no valid face is left");
    throw_if_fatal(issues.issues(), path);
  }
  // No surface at all (every point on one line or one spot): nothing to measure.
  if (std::none_of(working_to_input.begin(), working_to_input.end(), [&](int f) { return areas[f] > zero_area; })) {
    issues.add_count(MeshProblem::kEmpty, Severity::kFatal, 1, "every face has zero area");
    throw_if_fatal(issues.issues(), path);
  }

  out.working_to_input_face = FaceData<int>(std::move(working_to_input));
  TriangleMesh unit_working = make_mesh(unit_vertices, working);
  const MeshTopology topo = build_topology(unit_working);

  bool orientable = true;
  std::vector<int> flipped = make_orientation_consistent(unit_working, topo, orientable);
  for (int& f : flipped) f = out.working_to_input_face[f];
  issues.add(
      MeshProblem::kInconsistentOrientation, Severity::kRepaired, flipped, "face", "faces",
      orientable ? "flipped to agree with their neighbours" : "the surface is not orientable; flipped where possible");
  std::vector<int> inverted = orient_outward(unit_working, topo);
  out.working = TriangleMesh{vertices, std::move(unit_working.faces)};
  issues.add(MeshProblem::kInvertedOrientation, Severity::kRepaired, inverted, "component", "components",
             "faced inward; flipped to face outward");

  issues.add(MeshProblem::kNonManifoldVertex, Severity::kWarning, non_manifold_vertices(out.working, topo), "vertex",
             "vertices", "faces meet in several fans");
  std::vector<int> isolated;
  for (int v = 0; v < nv; ++v)
    if (topo.vertex_faces.row_size(v) == 0) isolated.push_back(v);
  issues.add(MeshProblem::kIsolatedVertex, Severity::kWarning, isolated, "vertex", "vertices",
             "in no face; they take the label of the nearest point of the body surface");
  if (topo.num_components > 1)
    issues.add_count(MeshProblem::kSeveralComponents, Severity::kWarning, topo.num_components,
                     count_of(topo.num_components, "connected component", "connected components"));
  int boundary_edges = 0;
  for (int e = 0; e < topo.num_edges(); ++e) boundary_edges += topo.is_boundary_edge(e);
  if (boundary_edges > 0)
    issues.add_count(MeshProblem::kOpenBoundary, Severity::kWarning, boundary_edges,
                     count_of(boundary_edges, "boundary edge", "boundary edges") + " in " +
                         count_of(topo.boundary_loops.size(), "loop", "loops"));
  out.issues = std::move(issues.issues());
  return out;
}

ValidatedMesh load_mesh(const std::string& path) {
  const PolygonSoup soup = read_polygon_soup(path);
  try {
    return validate_mesh(soup, path);
  } catch (const std::bad_alloc&) {
    // The soup's own size: validation holds it twice over (the input and the
    // working mesh) besides the topology.
    std::size_t bytes = soup.points.size() * sizeof(Eigen::Vector3d);
    for (const auto& polygon : soup.polygons) bytes += sizeof(polygon) + polygon.size() * sizeof(int);
    throw InputError(path, "not enough memory to validate its " + count_of(soup.points.size(), "vertex", "vertices") +
                               " and " + count_of(soup.polygons.size(), "face", "faces") + " (as read they take " +
                               byte_size_text(static_cast<double>(bytes)) + "; validation needs several times that)");
  }
}

}  // namespace patchseg
