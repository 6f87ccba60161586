#include "host/param/intrinsic_delaunay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "host/core/error.hpp"

namespace patchseg {
namespace {

// Neighbour across edge k of a face: (face, edge index in it), or face -1.
struct Across {
  int face = -1;
  int edge = -1;
};

struct Flipper {
  Triangles& faces;
  FaceEdgeLengths& lengths;
  std::vector<Across> across;  // 3 per face

  Across& adj(int f, int k) { return across[3 * f + k]; }

  double half_cot_sum(int f, int k) {
    const Across g = adj(f, k);
    const Eigen::Vector3d lf = lengths.row(f).transpose();
    const Eigen::Vector3d lg = lengths.row(g.face).transpose();
    // Edge k of f is opposite corner k+2; edge m of g opposite corner m+2.
    return half_cotangent(lf, (k + 2) % 3) + half_cotangent(lg, (g.edge + 2) % 3);
  }

  // Flips edge k of face f; returns false when the flip is impossible.
  bool flip(int f, int k) {
    const Across ga = adj(f, k);
    const int g = ga.face, m = ga.edge;
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3, m1 = (m + 1) % 3, m2 = (m + 2) % 3;
    const int a = faces(f, k), b = faces(f, k1), c = faces(f, k2), d = faces(g, m2);
    if (c == d) return false;
    const double lab = lengths(f, k), lbc = lengths(f, k1), lca = lengths(f, k2);
    const double lad = lengths(g, m1), ldb = lengths(g, m2);
    // Lay the quad out with a at the origin and b on +x; c above, d below.
    const double cx = (lab * lab + lca * lca - lbc * lbc) / (2.0 * lab);
    const double cy = std::sqrt(std::max(0.0, lca * lca - cx * cx));
    const double dx = (lab * lab + lad * lad - ldb * ldb) / (2.0 * lab);
    const double dy = -std::sqrt(std::max(0.0, lad * lad - dx * dx));
    const double lcd = std::hypot(cx - dx, cy - dy);
    if (!(lcd > 0.0) || !std::isfinite(lcd)) return false;
    const Across out_ca = adj(f, k2), out_bc = adj(f, k1);
    const Across out_ad = adj(g, m1), out_db = adj(g, m2);
    // f becomes (c, a, d): edges c-a, a-d, d-c; g becomes (d, b, c): d-b, b-c, c-d.
    faces.row(f) << c, a, d;
    lengths.row(f) << lca, lad, lcd;
    faces.row(g) << d, b, c;
    lengths.row(g) << ldb, lbc, lcd;
    set(f, 0, out_ca);
    set(f, 1, out_ad);
    set(g, 0, out_db);
    set(g, 1, out_bc);
    adj(f, 2) = {g, 2};
    adj(g, 2) = {f, 2};
    return true;
  }

  void set(int f, int k, Across other) {
    adj(f, k) = other;
    if (other.face >= 0) adj(other.face, other.edge) = {f, k};
  }
};

}  // namespace

IntrinsicTriangulation intrinsic_delaunay(const TriangleMesh& mesh, const IntrinsicDelaunayOptions& options) {
  IntrinsicTriangulation result;
  result.faces = mesh.faces;
  result.lengths = face_edge_lengths(mesh);
  const int num_faces = mesh.num_faces();
  const int n = mesh.num_vertices();
  Flipper flipper{result.faces, result.lengths, std::vector<Across>(3 * std::size_t(num_faces))};

  // Pair the half-edges by sorting undirected keys.
  struct Key {
    std::int64_t key;
    int face;
    int edge;
  };
  std::vector<Key> keys;
  keys.reserve(3 * std::size_t(num_faces));
  for (int f = 0; f < num_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces(f, k), b = mesh.faces(f, (k + 1) % 3);
      keys.push_back({std::int64_t(std::min(a, b)) * n + std::max(a, b), f, k});
    }
  std::sort(keys.begin(), keys.end(),
            [](const Key& x, const Key& y) { return x.key != y.key ? x.key < y.key : x.face < y.face; });
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j].key == keys[i].key) ++j;
    if (j - i > 2)
      throw Error("the intrinsic Delaunay flips met a non-manifold edge in face " + std::to_string(keys[i].face));
    if (j - i == 2) {
      flipper.adj(keys[i].face, keys[i].edge) = {keys[i + 1].face, keys[i + 1].edge};
      flipper.adj(keys[i + 1].face, keys[i + 1].edge) = {keys[i].face, keys[i].edge};
    }
    i = j;
  }

  // Work stack of (face, edge); an edge may be on it more than once.
  std::vector<std::pair<int, int>> stack;
  for (int f = 0; f < num_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const Across g = flipper.adj(f, k);
      if (g.face > f) stack.emplace_back(f, k);
    }
  const long long max_flips = static_cast<long long>(options.max_flips_per_face) * num_faces;
  while (!stack.empty() && result.flips < max_flips) {
    const auto [f, k] = stack.back();
    stack.pop_back();
    const Across g = flipper.adj(f, k);
    if (g.face < 0) continue;
    if (!(flipper.half_cot_sum(f, k) < -0.5 * options.tolerance)) continue;
    if (!flipper.flip(f, k)) continue;
    ++result.flips;
    // The four outer edges of the new pair may have stopped being Delaunay.
    stack.emplace_back(f, 0);
    stack.emplace_back(f, 1);
    stack.emplace_back(g.face, 0);
    stack.emplace_back(g.face, 1);
  }
  return result;
}

}  // namespace patchseg
