// ICH (Xin and Wang 2009): exact single-source geodesics on a triangle mesh.
//
// A window is an interval [b0, b1] of an edge lit by a (pseudo-)source whose
// position I is known in the edge's local frame, with sigma the geodesic
// distance from the true source to that pseudo-source. Windows and
// pseudo-source events share one priority queue keyed by their smallest
// distance. Popping a window unfolds it into the face beyond its edge: the
// opposite vertex gets a distance when the ray from I to it passes through the
// window, and the window splits into at most two children on the face's other
// edges. Pruning uses ICH's window filtering theorem (vertex distances at the
// edge endpoints and at the face's third vertex) and its one-angle-one-split
// rule; a saddle or boundary vertex becomes a pseudo-source that emits windows
// only into the directions a shortest path can leave it in.
//
// Frames. Every (face, local edge) pair is a "slot". A window lives in the
// frame of its edge: x runs along the edge from edges(e, 0) to edges(e, 1), and
// y > 0 points into the face the window is about to enter (its into-slot). The
// source therefore has y < 0. Each slot stores the opposite vertex in this
// frame, so unfolding needs no square roots beyond the window's own distances.

#include "host/geodesic/ich_geodesic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "host/core/error.hpp"

namespace patchseg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// Tolerances, all relative, defined once.
// A closed fan whose corner angles sum to more than 2 pi + kSaddleSlack is a saddle.
constexpr double kSaddleSlack = 1e-10;
// A face whose doubled area is below kDegenerateArea times its longest edge squared is
// treated as zero-area; an edge shorter than kDegenerateLength times the mean edge
// length carries no windows.
constexpr double kDegenerateArea = 1e-12;
constexpr double kDegenerateLength = 1e-12;
// Points of an edge closer than kSplitSlack times its length count as one point, so a
// ray through a window's end point still reaches the vertex behind it.
constexpr double kSplitSlack = 1e-12;
// A distance must be lower by this relative margin to replace a vertex distance, and
// higher by it for a window to be pruned (near ties are kept, never pruned).
constexpr double kDistanceSlack = 1e-12;
// Angular margin (radians) kept around the directions a pseudo-source must emit into.
constexpr double kAngleSlack = 1e-9;

struct Vec2 {
  double x, y;
};
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }

// Where the line through p and q (p.y != q.y) meets y = 0.
inline double axis_crossing(Vec2 p, Vec2 q) { return p.x + (q.x - p.x) * (-p.y) / (q.y - p.y); }

inline bool exceeds(double a, double b) { return a > b + kDistanceSlack * b; }

enum class Route : unsigned char { kNone, kSource, kEdge, kWindow };

}  // namespace

struct IchGeodesicSolver::Impl {
  // ---- Static layout of the mesh ---------------------------------------------
  struct Slot {             // face f, local edge k (corner k to k+1), opposite corner k+2
    double cx = 0, cy = 0;  // opposite vertex in the edge frame (face on +y)
    double length = 0;      // edge length
    int edge = -1;
    int opposite = -1;                         // opposite vertex
    int corner = -1;                           // the opposite vertex's corner (index into corners)
    int child_edge[2] = {-1, -1};              // [0] edge A-C, [1] edge C-B (A = edges(e,0), B = edges(e,1))
    int child_slot[2] = {-1, -1};              // their slots in the same face
    bool child_from_near[2] = {false, false};  // [0]: A-C starts at A; [1]: C-B starts at C
    double child_length[2] = {0, 0};
    bool valid = false;  // face usable (no repeated vertex) and edge long enough
  };
  struct Corner {  // one face at a vertex, in fan order
    int face = -1;
    int slot_opposite = -1;           // slot of the edge opposite the vertex
    int edge_in = -1, edge_out = -1;  // fan order enters through edge_in, leaves through edge_out
    int vertex_in = -1;               // other end of edge_in
    double angle = 0;                 // corner angle
    double chain_start = 0;           // start angle along the fan (from the fan's first edge)
    double source_start = 0;          // start angle in the source-angle convention
    int fan = -1;
  };
  struct Fan {
    int begin = 0, end = 0;  // corner range
    bool cyclic = false;
    double total = 0;
  };
  struct VertexInfo {
    int corner_begin = 0, corner_end = 0;
    int fan_begin = 0, fan_end = 0;
    double total_angle = 0;
    bool pseudo = false;    // saddle, boundary, non-manifold or next to a zero-area face
    bool emit_all = false;  // emits into every direction (no fan order to rely on)
  };

  // ---- Per-source state ----------------------------------------------------------
  struct VertexState {
    double dist = kInf;
    double angle = 0;                   // source angle when the route starts at the true source
    double route_x = 0;                 // window route: where the last segment crosses the edge
    double route_ix = 0, route_iy = 0;  // window route: pseudo-source in the edge frame
    int stamp = 0;
    int birth = 0;        // bumped each time the distance drops (stales old windows)
    int pred = -1;        // edge route: previous vertex; window route: pseudo-source
    int route_slot = -1;  // window route: into-slot of the window (C is its opposite)
    int route_from = -1;  // window route: from-slot of the window
    Route route = Route::kNone;
  };
  struct Window {
    double b0, b1;      // interval along the edge, from edges(e, 0)
    double sx, sy;      // pseudo-source in the edge frame (sy < 0)
    double d0, d1;      // distances from the pseudo-source to the interval ends
    double sigma;       // geodesic distance of the pseudo-source
    double rx, ry;      // source-rooted windows: the source's angle-0 direction in this frame
    double angle_base;  // source angle of (rx, ry)
    int into_slot, from_slot;
    int pseudo, birth, level;
    int parity;  // +1 when the source angle grows counter-clockwise in this frame
  };
  struct HeapItem {
    double key;
    int id;   // >= 0: window pool index; < 0: event of vertex -id - 1
    int aux;  // event: birth of the vertex when queued
  };

  const TriangleMesh& mesh;
  std::optional<MeshTopology> own_topo;  // built here unless the caller shares one
  const MeshTopology& topo;
  std::vector<double> edge_length;
  std::vector<Slot> slots;
  std::vector<int> edge_slot_offsets, edge_slot_values;  // slots on each edge
  std::vector<Corner> corners;
  std::vector<Fan> fans;
  std::vector<VertexInfo> vinfo;
  std::vector<int> vertex_edge_offsets, vertex_edge_values;  // incident edges

  std::vector<VertexState> vstate;
  std::vector<double> split_dist;  // per slot: best distance to the opposite vertex of a split
  std::vector<double> split_x;     // per slot: where that split's ray crosses the edge
  std::vector<int> split_stamp;
  std::vector<Window> pool;
  std::vector<int> free_windows;
  std::vector<HeapItem> heap;
  std::vector<int> resolve_stack;
  std::vector<char> resolved;
  int stamp = 0;
  int source = -1;
  double max_distance = kInf;
  IchStatistics stats;

  explicit Impl(const TriangleMesh& m) : mesh(m), own_topo(build_topology(m)), topo(*own_topo) { build_layout(); }
  Impl(const TriangleMesh& m, const MeshTopology& t) : mesh(m), topo(t) { build_layout(); }

  Eigen::Vector3d pos(int v) const { return mesh.vertices.row(v).transpose(); }

  // ---------------------------------------------------------------------------
  void build_layout() {
    const int nv = mesh.num_vertices();
    const int nf = mesh.num_faces();
    const int ne = topo.num_edges();
    edge_length.resize(ne);
    double mean_length = 0;
    for (int e = 0; e < ne; ++e) {
      edge_length[e] = (pos(topo.edges(e, 0)) - pos(topo.edges(e, 1))).norm();
      mean_length += edge_length[e];
    }
    mean_length = ne > 0 ? mean_length / ne : 1.0;
    const double min_length = kDegenerateLength * mean_length;

    std::vector<char> face_ok(nf, 1), face_degenerate(nf, 0);
    for (int f = 0; f < nf; ++f) {
      const int a = mesh.faces(f, 0), b = mesh.faces(f, 1), c = mesh.faces(f, 2);
      if (a == b || b == c || c == a) {
        face_ok[f] = 0;
        continue;
      }
      const Eigen::Vector3d pa = pos(a), pb = pos(b), pc = pos(c);
      const double longest = std::max({(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
      face_degenerate[f] = (pb - pa).cross(pc - pa).norm() <= kDegenerateArea * longest;
    }

    slots.assign(static_cast<std::size_t>(nf) * 3, Slot{});
    for (int f = 0; f < nf; ++f) {
      if (!face_ok[f]) continue;
      for (int k = 0; k < 3; ++k) {
        Slot& s = slots[f * 3 + k];
        const int e = topo.face_edges(f, k);
        s.edge = e;
        s.opposite = mesh.faces(f, (k + 2) % 3);
        s.length = edge_length[e];
        const int va = topo.edges(e, 0), vb = topo.edges(e, 1);
        const Eigen::Vector3d pa = pos(va), pb = pos(vb), pc = pos(s.opposite);
        if (s.length > min_length) {
          const Eigen::Vector3d axis = (pb - pa) / s.length;
          s.cx = (pc - pa).dot(axis);
          s.cy = (pc - pa).cross(axis).norm();
          s.valid = true;
        }
        // Child edges: A-C and C-B, looked up among the face's three edges.
        for (int j = 0; j < 3; ++j) {
          if (j == k) continue;
          const int ej = topo.face_edges(f, j);
          const int p = topo.edges(ej, 0), q = topo.edges(ej, 1);
          const bool has_a = p == va || q == va;
          const int which = has_a ? 0 : 1;
          s.child_edge[which] = ej;
          s.child_slot[which] = f * 3 + j;
          s.child_length[which] = edge_length[ej];
          s.child_from_near[which] = which == 0 ? (p == va) : (p == s.opposite);
        }
      }
    }

    // Slots on each edge.
    edge_slot_offsets.assign(ne + 1, 0);
    for (int f = 0; f < nf; ++f)
      if (face_ok[f])
        for (int k = 0; k < 3; ++k) ++edge_slot_offsets[topo.face_edges(f, k) + 1];
    for (int e = 0; e < ne; ++e) edge_slot_offsets[e + 1] += edge_slot_offsets[e];
    edge_slot_values.assign(edge_slot_offsets[ne], -1);
    {
      std::vector<int> fill(edge_slot_offsets.begin(), edge_slot_offsets.end() - 1);
      for (int f = 0; f < nf; ++f)
        if (face_ok[f])
          for (int k = 0; k < 3; ++k) edge_slot_values[fill[topo.face_edges(f, k)]++] = f * 3 + k;
    }

    // Incident edges of each vertex.
    vertex_edge_offsets.assign(nv + 1, 0);
    for (int e = 0; e < ne; ++e) {
      if (topo.edges(e, 0) == topo.edges(e, 1)) continue;
      ++vertex_edge_offsets[topo.edges(e, 0) + 1];
      ++vertex_edge_offsets[topo.edges(e, 1) + 1];
    }
    for (int v = 0; v < nv; ++v) vertex_edge_offsets[v + 1] += vertex_edge_offsets[v];
    vertex_edge_values.assign(vertex_edge_offsets[nv], -1);
    {
      std::vector<int> fill(vertex_edge_offsets.begin(), vertex_edge_offsets.end() - 1);
      for (int e = 0; e < ne; ++e) {
        if (topo.edges(e, 0) == topo.edges(e, 1)) continue;
        vertex_edge_values[fill[topo.edges(e, 0)]++] = e;
        vertex_edge_values[fill[topo.edges(e, 1)]++] = e;
      }
    }

    build_fans(face_ok, face_degenerate);

    for (int f = 0; f < nf; ++f) {
      if (!face_ok[f]) continue;
      for (int k = 0; k < 3; ++k) {
        Slot& s = slots[f * 3 + k];
        const VertexInfo& info = vinfo[s.opposite];
        for (int c = info.corner_begin; c < info.corner_end; ++c)
          if (corners[c].face == f) s.corner = c;
      }
    }

    vstate.assign(nv, VertexState{});
    split_dist.assign(slots.size(), kInf);
    split_x.assign(slots.size(), 0.0);
    split_stamp.assign(slots.size(), 0);
  }

  double corner_angle(int f, int c) const {
    const Eigen::Vector3d p = pos(mesh.faces(f, c));
    const Eigen::Vector3d a = pos(mesh.faces(f, (c + 1) % 3)) - p;
    const Eigen::Vector3d b = pos(mesh.faces(f, (c + 2) % 3)) - p;
    return std::atan2(a.cross(b).norm(), a.dot(b));
  }

  // Orders each vertex's faces into fans (maximal chains or cycles of faces
  // sharing manifold edges at the vertex) and fixes the angle conventions.
  void build_fans(const std::vector<char>& face_ok, const std::vector<char>& face_degenerate) {
    const int nv = mesh.num_vertices();
    vinfo.assign(nv, VertexInfo{});
    corners.clear();
    fans.clear();
    struct Local {
      int face, c, e_next, e_prev;
      double angle;
      bool used;
    };
    std::vector<Local> local;
    std::vector<int> forward, backward;
    for (int v = 0; v < nv; ++v) {
      VertexInfo& info = vinfo[v];
      local.clear();
      for (const int* f = topo.vertex_faces.row_begin(v); f != topo.vertex_faces.row_end(v); ++f) {
        if (!face_ok[*f]) continue;
        for (int c = 0; c < 3; ++c) {
          if (mesh.faces(*f, c) != v) continue;
          local.push_back(
              {*f, c, topo.face_edges(*f, c), topo.face_edges(*f, (c + 2) % 3), corner_angle(*f, c), false});
          if (face_degenerate[*f]) info.emit_all = true;
        }
      }
      // The corner on the other side of `edge` from local corner `from`, if the edge is manifold.
      const auto across = [&](int from, int edge) -> int {
        if (topo.edge_faces.row_size(edge) != 2) return -1;
        const int* ef = topo.edge_faces.row_begin(edge);
        const int other = ef[0] == local[from].face ? ef[1] : ef[0];
        if (other == local[from].face) return -1;
        for (int i = 0; i < static_cast<int>(local.size()); ++i)
          if (local[i].face == other) return i;
        return -1;
      };
      info.corner_begin = static_cast<int>(corners.size());
      info.fan_begin = static_cast<int>(fans.size());
      double source_offset = 0;
      while (true) {
        int c0 = -1;
        for (int i = 0; i < static_cast<int>(local.size()); ++i)
          if (!local[i].used) {
            c0 = i;
            break;
          }
        if (c0 < 0) break;
        // Forward (counter-clockwise for c0's orientation): enter through the edge to
        // c0's next corner, leave through the edge from its previous corner.
        forward.assign(1, c0);
        std::vector<int> in_edge(local.size(), -1), out_edge(local.size(), -1);
        in_edge[c0] = local[c0].e_next;
        out_edge[c0] = local[c0].e_prev;
        local[c0].used = true;
        bool cyclic = false;
        for (int cur = c0;;) {
          const int next = across(cur, out_edge[cur]);
          if (next < 0) break;
          if (next == c0) {
            cyclic = true;
            break;
          }
          if (local[next].used) break;
          local[next].used = true;
          in_edge[next] = out_edge[cur];
          out_edge[next] = local[next].e_next == in_edge[next] ? local[next].e_prev : local[next].e_next;
          forward.push_back(next);
          cur = next;
        }
        backward.clear();
        if (!cyclic) {
          for (int cur = c0, edge = in_edge[c0];;) {
            const int prev = across(cur, edge);
            if (prev < 0 || local[prev].used) break;
            local[prev].used = true;
            out_edge[prev] = edge;
            in_edge[prev] = local[prev].e_next == edge ? local[prev].e_prev : local[prev].e_next;
            backward.push_back(prev);
            cur = prev;
            edge = in_edge[prev];
          }
        }
        Fan fan;
        fan.begin = static_cast<int>(corners.size());
        fan.cyclic = cyclic;
        // Chain order: backward part reversed, then forward part.
        std::vector<int> chain(backward.rbegin(), backward.rend());
        chain.insert(chain.end(), forward.begin(), forward.end());
        double chain_angle = 0;
        for (int i : chain) {
          Corner corner;
          corner.face = local[i].face;
          corner.slot_opposite = local[i].face * 3 + (local[i].c + 1) % 3;
          corner.edge_in = in_edge[i];
          corner.edge_out = out_edge[i];
          corner.vertex_in = topo.edges(in_edge[i], 0) == v ? topo.edges(in_edge[i], 1) : topo.edges(in_edge[i], 0);
          corner.angle = local[i].angle;
          corner.chain_start = chain_angle;
          corner.fan = static_cast<int>(fans.size());
          chain_angle += corner.angle;
          corners.push_back(corner);
        }
        fan.end = static_cast<int>(corners.size());
        fan.total = chain_angle;
        // Source angles: the forward part first, from 0 at c0's first edge; then the
        // backward part, continuing past the boundary from the fan's far end.
        double a = source_offset;
        const int nb = static_cast<int>(backward.size());
        for (int i = fan.begin + nb; i < fan.end; ++i) {
          corners[i].source_start = a;
          a += corners[i].angle;
        }
        for (int i = fan.begin; i < fan.begin + nb; ++i) {
          corners[i].source_start = a;
          a += corners[i].angle;
        }
        source_offset = a;
        fans.push_back(fan);
      }
      info.corner_end = static_cast<int>(corners.size());
      info.fan_end = static_cast<int>(fans.size());
      info.total_angle = source_offset;
      const int nfans = info.fan_end - info.fan_begin;
      if (nfans > 1) info.pseudo = true;
      if (nfans == 1) {
        const Fan& fan = fans[info.fan_begin];
        if (!fan.cyclic || fan.total > 2 * kPi + kSaddleSlack) info.pseudo = true;
      }
      if (info.emit_all) info.pseudo = true;
    }
  }

  // ---- Per-source helpers ------------------------------------------------------
  VertexState& state(int v) {
    VertexState& s = vstate[v];
    if (s.stamp != stamp) {
      s.stamp = stamp;
      s.dist = kInf;
      s.birth = 0;
      s.route = Route::kNone;
      s.pred = -1;
    }
    return s;
  }
  double dist(int v) const {
    const VertexState& s = vstate[v];
    return s.stamp == stamp ? s.dist : kInf;
  }

  // A 4-ary min-heap on the key: half the levels of a binary heap, and the four
  // children of a node share a cache line.
  void push_heap_item(double key, int id, int aux) {
    const HeapItem item{key, id, aux};
    heap.push_back(item);
    std::size_t i = heap.size() - 1;
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!(key < heap[parent].key)) break;
      heap[i] = heap[parent];
      i = parent;
    }
    heap[i] = item;
    if (static_cast<std::int64_t>(heap.size()) > stats.max_queue_size)
      stats.max_queue_size = static_cast<std::int64_t>(heap.size());
  }

  HeapItem pop_heap_item() {
    const HeapItem top = heap.front();
    const HeapItem last = heap.back();
    heap.pop_back();
    const std::size_t n = heap.size();
    if (n == 0) return top;
    std::size_t i = 0;
    while (true) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t end = std::min(first + 4, n);
      for (std::size_t c = first + 1; c < end; ++c)
        if (heap[c].key < heap[best].key) best = c;
      if (!(heap[best].key < last.key)) break;
      heap[i] = heap[best];
      i = best;
    }
    heap[i] = last;
    return top;
  }

  int allocate_window() {
    if (!free_windows.empty()) {
      const int id = free_windows.back();
      free_windows.pop_back();
      return id;
    }
    pool.emplace_back();
    return static_cast<int>(pool.size()) - 1;
  }

  // The vertex got a shorter path; pseudo-sources queue an event to emit windows.
  bool improve(int v, double d) {
    VertexState& s = state(v);
    if (!(d < s.dist - kDistanceSlack * d)) return false;
    s.dist = d;
    ++s.birth;
    if (vinfo[v].pseudo && d <= max_distance) push_heap_item(d, -v - 1, s.birth);
    return true;
  }

  // Common tail of window construction: distances, key, filters, queueing (one window
  // per face beyond the edge).
  void emit(Window w, int edge, int from_slot) {
    const double length = edge_length[edge];
    const Vec2 src{w.sx, w.sy};
    w.d0 = norm(src - Vec2{w.b0, 0});
    w.d1 = norm(src - Vec2{w.b1, 0});
    const double key = w.sigma + ((w.sx >= w.b0 && w.sx <= w.b1) ? -w.sy : std::min(w.d0, w.d1));
    if (key > max_distance) return;
    // Window filtering theorem: an edge end point that already reaches the far end of
    // the interval more cheaply makes the whole window useless.
    if (exceeds(w.sigma + w.d1, dist(topo.edges(edge, 0)) + w.b1)) return;
    if (exceeds(w.sigma + w.d0, dist(topo.edges(edge, 1)) + (length - w.b0))) return;
    w.from_slot = from_slot;
    const int from_face = from_slot / 3;
    for (int i = edge_slot_offsets[edge]; i < edge_slot_offsets[edge + 1]; ++i) {
      const int slot = edge_slot_values[i];
      if (slot / 3 == from_face) continue;
      w.into_slot = slot;
      const int id = allocate_window();
      pool[id] = w;
      push_heap_item(key, id, 0);
      ++stats.windows_created;
    }
  }

  // Child of window `w` (entering slot `s`) on the face's child edge `which`
  // (0: A-C, 1: C-B), lit by the rays through the parent-frame edge points xa and
  // xb (either may be the opposite vertex itself, flagged by a_is_c / b_is_c).
  void make_child(const Window& w, const Slot& s, int which, double xa, bool a_is_c, double xb, bool b_is_c) {
    const double len = s.child_length[which];
    const int edge = s.child_edge[which];
    if (!(len > 0) || edge_length[edge] <= 0) return;
    const Vec2 c{s.cx, s.cy};
    Vec2 origin, u;
    double sign;
    const bool near = s.child_from_near[which];
    if (which == 0) {  // A-C
      if (near) {
        origin = {0, 0};
        u = (1.0 / len) * c;
        sign = 1;
      } else {
        origin = c;
        u = (-1.0 / len) * c;
        sign = -1;
      }
    } else {  // C-B
      const Vec2 b{s.length, 0};
      if (near) {
        origin = c;
        u = (1.0 / len) * (b - c);
        sign = 1;
      } else {
        origin = b;
        u = (1.0 / len) * (c - b);
        sign = -1;
      }
    }
    const auto to_child = [&](Vec2 p) {
      const Vec2 q = p - origin;
      return Vec2{dot(q, u), sign * cross(u, q)};
    };
    const Vec2 src = to_child(Vec2{w.sx, w.sy});
    if (!(src.y < 0)) return;  // numerically degenerate: the rays run along the child edge
    // Position of the opposite vertex C along the child edge.
    // A-C starting at A ends at C; C-B starting at C starts there.
    const double c_pos = which == 0 ? (near ? len : 0.0) : (near ? 0.0 : len);
    const auto hit = [&](double x, bool is_c) {
      if (is_c) return c_pos;
      const Vec2 p = to_child(Vec2{x, 0});
      if (!(p.y > src.y)) return p.x > src.x ? len : 0.0;
      return axis_crossing(src, p);
    };
    double h0 = hit(xa, a_is_c), h1 = hit(xb, b_is_c);
    if (h0 > h1) std::swap(h0, h1);
    h0 = std::clamp(h0, 0.0, len);
    h1 = std::clamp(h1, 0.0, len);
    if (!(h1 >= h0)) return;
    Window child;
    child.b0 = h0;
    child.b1 = h1;
    child.sx = src.x;
    child.sy = src.y;
    child.sigma = w.sigma;
    child.rx = dot(Vec2{w.rx, w.ry}, u);
    child.ry = sign * cross(u, Vec2{w.rx, w.ry});
    child.angle_base = w.angle_base;
    child.parity = w.parity * static_cast<int>(sign);
    child.pseudo = w.pseudo;
    child.birth = w.birth;
    child.level = w.level + 1;
    emit(child, edge, s.child_slot[which]);
  }

  void record_window_route(int v, const Window& w, double x) {
    VertexState& s = vstate[v];
    s.route = Route::kWindow;
    s.pred = w.pseudo;
    s.route_slot = w.into_slot;
    s.route_from = w.from_slot;
    s.route_x = x;
    s.route_ix = w.sx;
    s.route_iy = w.sy;
    if (w.pseudo == source) {
      const Slot& sl = slots[w.into_slot];
      const Vec2 d = Vec2{sl.cx, sl.cy} - Vec2{w.sx, w.sy};
      const Vec2 r{w.rx, w.ry};
      s.angle = wrap_angle(w.angle_base + w.parity * std::atan2(cross(r, d), dot(r, d)));
    }
  }

  double wrap_angle(double a) const {
    const double total = vinfo[source].total_angle;
    if (a < 0) a += total;
    if (a >= total) a -= total;
    return std::clamp(a, 0.0, std::nextafter(total, 0.0));
  }

  void propagate(const Window& w) {
    const Slot& s = slots[w.into_slot];
    if (!s.valid) return;
    const Vec2 src{w.sx, w.sy};
    const Vec2 c{s.cx, s.cy};
    const double length = s.length;
    const double slack = kSplitSlack * length;
    // Third-vertex filter: C plus a straight segment beats the window on all of it.
    const double dc = dist(s.opposite);
    if (dc < kInf) {
      const double far2 = std::max((c.x - w.b0) * (c.x - w.b0), (c.x - w.b1) * (c.x - w.b1)) + c.y * c.y;
      const double key = w.sigma + ((w.sx >= w.b0 && w.sx <= w.b1) ? -w.sy : std::min(w.d0, w.d1));
      if (exceeds(key, dc + std::sqrt(far2))) return;
    }
    ++stats.windows_propagated;
    const double xc = c.y - src.y > 0 ? axis_crossing(src, c) : (c.x > src.x ? kInf : -kInf);
    const bool sees_c = xc >= w.b0 - slack && xc <= w.b1 + slack;
    double dist_c = kInf;
    if (sees_c) {
      dist_c = w.sigma + norm(c - src);
      if (improve(s.opposite, dist_c)) record_window_route(s.opposite, w, std::clamp(xc, w.b0, w.b1));
    }
    if (xc <= w.b0 + slack) {
      make_child(w, s, 1, w.b0, false, w.b1, false);
      return;
    }
    if (xc >= w.b1 - slack) {
      make_child(w, s, 0, w.b0, false, w.b1, false);
      return;
    }
    // The window splits at C. One angle, one split: of the windows that split this
    // corner, the one closest to C keeps both children; a farther one loses the rays
    // that cross the closer one's ray to C inside the face, which that ray beats.
    const int slot = w.into_slot;
    if (split_stamp[slot] != stamp) {
      split_stamp[slot] = stamp;
      split_dist[slot] = kInf;
    }
    double left_end = w.b1, right_begin = w.b0;  // trimmed ranges of the two children
    bool left_full = true, right_full = true;
    if (!exceeds(dist_c, split_dist[slot])) {
      if (dist_c < split_dist[slot]) {
        split_dist[slot] = dist_c;
        split_x[slot] = xc;
      }
    } else {
      const double p = split_x[slot];
      if (xc < p - slack) {
        right_full = false;
        right_begin = p;
      } else if (xc > p + slack) {
        left_full = false;
        left_end = p;
      }
    }
    if (left_full)
      make_child(w, s, 0, w.b0, false, xc, true);
    else if (left_end > w.b0)
      make_child(w, s, 0, w.b0, false, std::min(left_end, xc), false);
    if (right_full)
      make_child(w, s, 1, xc, true, w.b1, false);
    else if (right_begin < w.b1)
      make_child(w, s, 1, std::max(right_begin, xc), false, w.b1, false);
  }

  // Window from pseudo-source (or source) `v` across the edge opposite it in
  // `corner`, covering the corner's directions [alpha, beta] measured from its
  // entering edge.
  void emit_from_vertex(int v, const Corner& corner, double alpha, double beta, double sigma, int birth) {
    const Slot& s = slots[corner.slot_opposite];
    if (!s.valid) return;
    const Vec2 src{s.cx, -s.cy};
    if (!(src.y < 0)) return;  // zero-area face: nothing to light beyond
    const int edge = s.edge;
    const double length = s.length;
    const bool in_is_first = topo.edges(edge, 0) == corner.vertex_in;
    const Vec2 e_in{in_is_first ? 0.0 : length, 0};
    const Vec2 e_out{in_is_first ? length : 0.0, 0};
    const Vec2 r = (1.0 / norm(e_in - src)) * (e_in - src);
    const double turn = cross(r, e_out - src) >= 0 ? 1.0 : -1.0;
    const auto at = [&](double angle) {
      if (angle <= 0) return e_in.x;
      if (angle >= corner.angle) return e_out.x;
      const double cs = std::cos(angle), sn = turn * std::sin(angle);
      const Vec2 d{r.x * cs - r.y * sn, r.x * sn + r.y * cs};
      if (!(d.y > 0)) return e_out.x;
      return std::clamp(src.x + d.x * (-src.y) / d.y, 0.0, length);
    };
    double b0 = at(alpha), b1 = at(beta);
    if (b0 > b1) std::swap(b0, b1);
    Window w;
    w.b0 = b0;
    w.b1 = b1;
    w.sx = src.x;
    w.sy = src.y;
    w.sigma = sigma;
    w.rx = r.x;
    w.ry = r.y;
    w.angle_base = corner.source_start;
    w.parity = static_cast<int>(turn);
    w.pseudo = v;
    w.birth = birth;
    w.level = 0;
    emit(w, edge, corner.slot_opposite);
  }

  // Relaxes the edges of `v` (edge paths are always valid) and emits windows.
  void relax_edges(int v, double d) {
    for (int i = vertex_edge_offsets[v]; i < vertex_edge_offsets[v + 1]; ++i) {
      const int e = vertex_edge_values[i];
      const int n = topo.edges(e, 0) == v ? topo.edges(e, 1) : topo.edges(e, 0);
      const double dn = d + edge_length[e];
      if (dn > max_distance) continue;
      if (improve(n, dn)) {
        VertexState& sn = vstate[n];
        sn.route = Route::kEdge;
        sn.pred = v;
        if (v == source) sn.angle = edge_source_angle(v, e);
      }
    }
  }

  double edge_source_angle(int v, int e) const {
    const VertexInfo& info = vinfo[v];
    for (int c = info.corner_begin; c < info.corner_end; ++c)
      if (corners[c].edge_in == e) return corners[c].source_start;
    for (int c = info.corner_begin; c < info.corner_end; ++c)
      if (corners[c].edge_out == e) return wrap_angle(corners[c].source_start + corners[c].angle);
    return std::numeric_limits<double>::quiet_NaN();
  }

  // Direction (fan chain angle) back along the path that reached pseudo-source v,
  // and the fan it lies in; fan < 0 when unknown.
  void incoming_direction(int v, int& fan, double& chain_angle) const {
    const VertexState& s = vstate[v];
    const VertexInfo& info = vinfo[v];
    fan = -1;
    chain_angle = 0;
    if (s.route == Route::kEdge) {
      for (int c = info.corner_begin; c < info.corner_end; ++c) {
        const Corner& corner = corners[c];
        const int e_in = corner.edge_in, e_out = corner.edge_out;
        const int other_in = corner.vertex_in;
        if (other_in == s.pred && topo.edges(e_in, 0) != topo.edges(e_in, 1)) {
          fan = corner.fan;
          chain_angle = corner.chain_start;
          return;
        }
        const int other_out = topo.edges(e_out, 0) == v ? topo.edges(e_out, 1) : topo.edges(e_out, 0);
        if (other_out == s.pred) {
          fan = corner.fan;
          chain_angle = corner.chain_start + corner.angle;
          return;
        }
      }
    } else if (s.route == Route::kWindow) {
      const Slot& sl = slots[s.route_slot];
      if (sl.corner < 0) return;
      const Corner& corner = corners[sl.corner];
      // In the slot frame: A = (0,0), B = (L,0), C = v; the path arrives through (x, 0).
      const Vec2 c{sl.cx, sl.cy};
      const Vec2 back = Vec2{s.route_x, 0} - c;
      const bool in_is_a = corner.vertex_in == topo.edges(sl.edge, 0);
      const Vec2 in_dir = Vec2{in_is_a ? 0.0 : sl.length, 0} - c;
      fan = corner.fan;
      chain_angle = corner.chain_start + std::atan2(std::abs(cross(in_dir, back)), dot(in_dir, back));
    }
  }

  void emit_pseudo_source(int v) {
    const VertexState& s = vstate[v];
    const VertexInfo& info = vinfo[v];
    ++stats.pseudo_sources;
    int in_fan = -1;
    double phi = 0;
    if (!info.emit_all) incoming_direction(v, in_fan, phi);
    for (int c = info.corner_begin; c < info.corner_end; ++c) {
      const Corner& corner = corners[c];
      if (corner.fan != in_fan) {
        emit_from_vertex(v, corner, 0, corner.angle, s.dist, s.birth);
        continue;
      }
      // A shortest path through v leaves at least pi away from where it came in, on
      // both sides (on a boundary fan, only the side that stays on the surface counts).
      const Fan& fan = fans[corner.fan];
      const double a = corner.chain_start, b = a + corner.angle;
      double lo, hi;
      if (fan.cyclic) {
        double offset = std::fmod(a - phi, fan.total);
        if (offset < 0) offset += fan.total;
        lo = std::max(offset, kPi - kAngleSlack);
        hi = std::min(offset + corner.angle, fan.total - kPi + kAngleSlack);
        if (hi < lo) continue;
        emit_from_vertex(v, corner, lo - offset, hi - offset, s.dist, s.birth);
      } else {
        lo = std::max(a, phi + kPi - kAngleSlack);
        if (lo <= b) emit_from_vertex(v, corner, lo - a, corner.angle, s.dist, s.birth);
        hi = std::min(b, phi - kPi + kAngleSlack);
        if (hi >= a) emit_from_vertex(v, corner, 0, hi - a, s.dist, s.birth);
      }
    }
    relax_edges(v, s.dist);
  }

  // ---------------------------------------------------------------------------
  void compute(int src, const GeodesicOptions& options, GeodesicResult& result) {
    const int nv = mesh.num_vertices();
    if (src < 0 || src >= nv)
      throw Error("geodesic source vertex " + std::to_string(src) + " is outside the mesh's vertices [0, " +
                  std::to_string(nv) + ")");
    if (std::isnan(options.max_distance) || options.max_distance < 0)
      throw Error("the geodesic distance limit must be a non-negative number");
    if (++stamp == std::numeric_limits<int>::max()) {
      for (auto& s : vstate) s.stamp = 0;
      std::fill(split_stamp.begin(), split_stamp.end(), 0);
      stamp = 1;
    }
    source = src;
    max_distance = options.max_distance;
    stats = IchStatistics{};
    heap.clear();
    pool.clear();
    free_windows.clear();

    VertexState& s0 = state(src);
    s0.dist = 0;
    s0.route = Route::kSource;
    const VertexInfo& info = vinfo[src];
    for (int c = info.corner_begin; c < info.corner_end; ++c)
      emit_from_vertex(src, corners[c], 0, corners[c].angle, 0.0, 0);
    relax_edges(src, 0.0);

    while (!heap.empty()) {
      const HeapItem item = pop_heap_item();
      if (item.key > max_distance) break;
      if (item.id < 0) {
        const int v = -item.id - 1;
        if (vstate[v].birth != item.aux) continue;  // superseded by a shorter path
        emit_pseudo_source(v);
        continue;
      }
      const Window w = pool[item.id];
      free_windows.push_back(item.id);
      if (w.pseudo != source && vstate[w.pseudo].birth != w.birth) continue;  // stale pseudo-source
      if (w.level > 4 * mesh.num_faces() + 16) continue;                      // only degenerate input gets here
      const int edge = slots[w.into_slot].edge;
      if (exceeds(w.sigma + w.d1, dist(topo.edges(edge, 0)) + w.b1)) continue;
      if (exceeds(w.sigma + w.d0, dist(topo.edges(edge, 1)) + (edge_length[edge] - w.b0))) continue;
      propagate(w);
    }
    heap.clear();

    result.source = src;
    result.total_angle = info.total_angle;
    result.distance.values().assign(nv, kInf);
    result.source_angle.values().assign(nv, std::numeric_limits<double>::quiet_NaN());
    for (int v = 0; v < nv; ++v) {
      const double d = dist(v);
      if (d <= max_distance) result.distance[v] = d;
    }
    resolve_angles(result);
  }

  // Source angles: a vertex reached through a pseudo-source leaves the source in the
  // pseudo-source's direction.
  void resolve_angles(GeodesicResult& result) {
    const int nv = mesh.num_vertices();
    std::vector<double>& angle = result.source_angle.values();
    std::vector<char>& done = resolved;
    done.assign(nv, 0);
    for (int v = 0; v < nv; ++v) {
      if (done[v] || !(result.distance[v] < kInf)) continue;
      resolve_stack.clear();
      int u = v;
      double value = std::numeric_limits<double>::quiet_NaN();
      for (int guard = 0; guard <= nv; ++guard) {
        if (done[u]) {
          value = angle[u];
          break;
        }
        const VertexState& s = vstate[u];
        if (s.stamp != stamp || u == source) break;
        const bool rooted = (s.route == Route::kEdge || s.route == Route::kWindow) && s.pred == source;
        if (rooted) {
          value = s.angle;
          resolve_stack.push_back(u);
          break;
        }
        resolve_stack.push_back(u);
        if (s.pred < 0) break;
        u = s.pred;
      }
      for (int w : resolve_stack) {
        angle[w] = value;
        done[w] = 1;
      }
    }
    angle[source] = std::numeric_limits<double>::quiet_NaN();
  }

  // ---------------------------------------------------------------------------
  Eigen::Vector3d edge_point(int edge, double x) const {
    const Eigen::Vector3d a = pos(topo.edges(edge, 0)), b = pos(topo.edges(edge, 1));
    const double t = edge_length[edge] > 0 ? std::clamp(x / edge_length[edge], 0.0, 1.0) : 0.0;
    return a + t * (b - a);
  }

  // Appends the edge crossings of the straight segment from vertex `target`
  // (reached by a window) back to its pseudo-source.
  void trace_window(const VertexState& s, std::vector<Eigen::Vector3d>& path) const {
    const int ps = s.pred;
    int slot = s.route_from;
    int edge = slots[s.route_slot].edge;
    double x = s.route_x;
    Vec2 src{s.route_ix, -s.route_iy};  // in the from-face's own frame (face on +y)
    path.push_back(edge_point(edge, x));
    for (int step = 0; step <= 4 * mesh.num_faces() + 16; ++step) {
      if (slot < 0) return;
      const Slot& sl = slots[slot];
      const int f = slot / 3;
      for (int k = 0; k < 3; ++k)
        if (mesh.faces(f, k) == ps) return;  // the rest is a segment to the pseudo-source
      const Vec2 p{x, 0};
      const Vec2 dir = src - p;
      const Vec2 c{sl.cx, sl.cy};
      // Exit through A-C or C-B, whichever the ray leaves the face through last.
      double best_lambda = -kInf, best_t = 0;
      int best = -1;
      const Vec2 ends[2][2] = {{Vec2{0, 0}, c}, {c, Vec2{sl.length, 0}}};
      for (int which = 0; which < 2; ++which) {
        const Vec2 q0 = ends[which][0], q1 = ends[which][1];
        const Vec2 e = q1 - q0;
        const double den = cross(dir, e);
        if (den == 0) continue;
        const Vec2 w = q0 - p;
        const double lambda = cross(w, e) / den;
        const double t = cross(w, dir) / den;
        if (t < -1e-9 || t > 1 + 1e-9) continue;
        if (lambda > best_lambda) {
          best_lambda = lambda;
          best_t = std::clamp(t, 0.0, 1.0);
          best = which;
        }
      }
      if (best < 0 || best_lambda < 0) return;
      const int child_edge = sl.child_edge[best];
      const double len = sl.child_length[best];
      // Position along the child edge from its first vertex.
      const bool from_q0 = sl.child_from_near[best];
      const double along = (from_q0 ? best_t : 1.0 - best_t) * len;
      path.push_back(edge_point(child_edge, along));
      // Frame of the child edge with this face on -y, i.e. the next face's own frame.
      Vec2 origin, u;
      double sign;
      if (best == 0) {
        origin = from_q0 ? Vec2{0, 0} : c;
        u = (from_q0 ? 1.0 : -1.0) / len * c;
        sign = from_q0 ? 1 : -1;
      } else {
        const Vec2 b{sl.length, 0};
        origin = from_q0 ? c : b;
        u = (1.0 / len) * (from_q0 ? b - c : c - b);
        sign = from_q0 ? 1 : -1;
      }
      const Vec2 q = src - origin;
      src = Vec2{dot(q, u), sign * cross(u, q)};
      x = along;
      edge = child_edge;
      // The face across the child edge.
      int next = -1;
      for (int i = edge_slot_offsets[edge]; i < edge_slot_offsets[edge + 1]; ++i)
        if (edge_slot_values[i] / 3 != f) next = edge_slot_values[i];
      slot = next;
    }
  }

  std::vector<Eigen::Vector3d> trace_path(int target) const {
    const int nv = mesh.num_vertices();
    if (source < 0) throw Error("a geodesic path traced before any distances were computed");
    if (target < 0 || target >= nv)
      throw Error("geodesic path target " + std::to_string(target) + " is outside the mesh's vertices [0, " +
                  std::to_string(nv) + ")");
    std::vector<Eigen::Vector3d> path;
    if (!(dist(target) <= max_distance)) return path;
    path.push_back(pos(target));
    int v = target;
    for (int guard = 0; guard <= nv && v != source; ++guard) {
      const VertexState& s = vstate[v];
      if (s.stamp != stamp || s.pred < 0) break;
      if (s.route == Route::kWindow) trace_window(s, path);
      v = s.pred;
      path.push_back(pos(v));
    }
    return path;
  }
};

IchGeodesicSolver::IchGeodesicSolver(const TriangleMesh& mesh) : impl_(new Impl(mesh)) {}
IchGeodesicSolver::IchGeodesicSolver(const TriangleMesh& mesh, const MeshTopology& topology)
    : impl_(new Impl(mesh, topology)) {}
IchGeodesicSolver::~IchGeodesicSolver() { delete impl_; }

void IchGeodesicSolver::compute(int source, const GeodesicOptions& options, GeodesicResult& result) {
  impl_->compute(source, options, result);
}

std::vector<Eigen::Vector3d> IchGeodesicSolver::trace_path(int target) const { return impl_->trace_path(target); }

const IchStatistics& IchGeodesicSolver::statistics() const { return impl_->stats; }

GeodesicResult ich_geodesic(const TriangleMesh& mesh, int source, const GeodesicOptions& options) {
  IchGeodesicSolver solver(mesh);
  GeodesicResult result;
  solver.compute(source, options, result);
  return result;
}

}  // namespace patchseg
