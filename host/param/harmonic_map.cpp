#include "host/param/harmonic_map.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"
#include "host/geometry/dirichlet_solve.hpp"
#include "host/param/intrinsic_delaunay.hpp"
#include "host/param/mobius_centering.hpp"

namespace patchseg {

bool harmonic_extension(int num_vertices, const Triangles& faces, const FaceEdgeLengths& lengths,
                        const std::vector<int>& fixed, VertexData<Eigen::Vector2d>& values) {
  const int n = num_vertices;
  // -1: not in any face, -2: fixed, >= 0: unknown index.
  std::vector<int> unknown(n, -1);
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) unknown[faces(f, k)] = 0;
  for (int v : fixed) unknown[v] = -2;
  int num_unknowns = 0;
  for (int& u : unknown)
    if (u == 0) u = num_unknowns++;
  if (num_unknowns == 0) return true;

  // Vertices in no face have no edge, so their rows of `held` are never read.
  Eigen::MatrixXd held = Eigen::MatrixXd::Zero(n, 2);
  for (int v = 0; v < n; ++v)
    if (unknown[v] == -2) held.row(v) = values[v].transpose();
  if (!solve_dirichlet(cotangent_laplacian(n, faces, lengths), unknown, num_unknowns, held)) return false;
  for (int v = 0; v < n; ++v)
    if (unknown[v] >= 0) values[v] = held.row(v).transpose();
  return true;
}

constexpr NamedValue<HarmonicWeights> kWeightNames[] = {{HarmonicWeights::kCotangent, "cotan"},
                                                        {HarmonicWeights::kIntrinsicDelaunay, "intrinsic"},
                                                        {HarmonicWeights::kCotangentThenIntrinsicDelaunay, "auto"}};

HarmonicWeights parse_harmonic_weights(const std::string& name) {
  return value_named(kWeightNames, name, "harmonic map weights");
}

bool harmonic_map(const TriangleMesh& patch, const std::vector<int>& boundary, int center,
                  const HarmonicMapOptions& options, PlanarMap& map) {
  const int n = patch.num_vertices();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  map.kind = PatchMapKind::kHarmonic;
  map.flipped_faces = 0;
  map.uv.values().assign(n, Eigen::Vector2d(nan, nan));
  if (boundary.size() < 3) return false;
  for (int v : boundary)
    if (v == center) return false;

  // Dirichlet values: cumulative arc length around the loop (eq. 2).
  const std::size_t nb = boundary.size();
  std::vector<double> arc(nb + 1, 0.0);
  for (std::size_t k = 0; k < nb; ++k)
    arc[k + 1] = arc[k] + (patch.vertex(boundary[(k + 1) % nb]) - patch.vertex(boundary[k])).norm();
  if (!(arc[nb] > 0.0)) return false;
  for (std::size_t k = 0; k < nb; ++k) {
    const double theta = 2.0 * std::numbers::pi * arc[k] / arc[nb];
    map.uv[boundary[k]] = Eigen::Vector2d(std::cos(theta), std::sin(theta));
  }

  // One solve, Mobius step and fold count with the given weights, from the
  // boundary values above.
  const VertexData<Eigen::Vector2d> dirichlet = map.uv;
  const auto solve_with = [&](HarmonicWeights weights) {
    map.uv = dirichlet;
    bool solved = false;
    if (weights == HarmonicWeights::kIntrinsicDelaunay) {
      IntrinsicTriangulation intrinsic = intrinsic_delaunay(patch);
      solved = harmonic_extension(n, intrinsic.faces, intrinsic.lengths, boundary, map.uv);
      map.faces = std::move(intrinsic.faces);
    } else {
      solved = harmonic_extension(n, patch.faces, face_edge_lengths(patch), boundary, map.uv);
      map.faces = patch.faces;
    }
    if (!solved) return false;
    if (center >= 0) {
      if (center >= n || !(map.uv[center].squaredNorm() < 1.0)) return false;
      mobius_center(map, center);
    }
    map.flipped_faces = count_flipped_faces(map.uv, map.faces);
    return true;
  };
  if (options.weights == HarmonicWeights::kCotangentThenIntrinsicDelaunay) {
    if (solve_with(HarmonicWeights::kCotangent) && map.flipped_faces == 0) return true;
    return solve_with(HarmonicWeights::kIntrinsicDelaunay);
  }
  return solve_with(options.weights);
}

}  // namespace patchseg
