#include "host/mesh/mesh_perturbation.hpp"

#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include "host/core/error.hpp"
#include "host/core/fnv1a.hpp"
#include "host/mesh/mesh_geometry.hpp"

namespace patchseg {
namespace {

// One engine per defect, so that the draws of one do not depend on the
// amount of another (the faces removed at 5% are among those removed at 20%).
enum class Stream : std::uint64_t { kNoise = 1, kHoles = 2, kDebris = 3, kStray = 4 };

// Draws that are the same on every standard library (std::normal_distribution
// and std::uniform_real_distribution are not specified bit for bit).
class Draws {
 public:
  Draws(std::uint64_t seed, Stream stream) : engine_(fnv1a64(&stream, sizeof stream, fnv1a64(&seed, sizeof seed))) {}
  // Uniform in [0, 1): the top 53 bits.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in {0, ..., n - 1}.
  int below(int n) { return static_cast<int>(unit() * n); }
  // Standard normal, by Box-Muller (1 - unit() is in (0, 1], so the logarithm is finite).
  double normal() {
    const double radius = std::sqrt(-2.0 * std::log(1.0 - unit()));
    return radius * std::cos(2.0 * std::numbers::pi * unit());
  }
  Eigen::Vector3d normal_vector() { return {normal(), normal(), normal()}; }
  Eigen::Vector3d in_box(const Eigen::Vector3d& low, const Eigen::Vector3d& high) {
    Eigen::Vector3d p;
    for (int axis = 0; axis < 3; ++axis) p[axis] = low[axis] + unit() * (high[axis] - low[axis]);
    return p;
  }

 private:
  std::mt19937_64 engine_;  // its output sequence is fixed by the standard
};

void check_options(const TriangleMesh& mesh, const MeshPerturbationOptions& o) {
  if (mesh.num_vertices() == 0 || mesh.num_faces() == 0) throw Error("perturb: the mesh has no faces");
  if (!(o.noise >= 0.0)) throw Error("perturb: the noise must be at least 0, got " + std::to_string(o.noise));
  if (!(o.hole_fraction >= 0.0 && o.hole_fraction < 1.0))
    throw Error("perturb: the share of faces removed must be in [0, 1), got " + std::to_string(o.hole_fraction));
  if (o.debris_faces < 0 || o.stray_vertices < 0) throw Error("perturb: negative debris or stray vertex count");
  if (!(o.debris_size > 0.0)) throw Error("perturb: the debris size must be positive");
}

}  // namespace

std::string to_string(NoiseDirection direction) {
  return direction == NoiseDirection::kNormal ? "normal" : "isotropic";
}

NoiseDirection parse_noise_direction(const std::string& name) {
  if (name == "normal") return NoiseDirection::kNormal;
  if (name == "isotropic") return NoiseDirection::kIsotropic;
  throw Error("unknown noise direction '" + name + "' (normal or isotropic)");
}

std::uint64_t perturbation_seed(const std::string& mesh_name, std::uint64_t seed) {
  return fnv1a64(mesh_name.data(), mesh_name.size(), fnv1a64(&seed, sizeof seed));
}

double bounding_box_diagonal(const TriangleMesh& mesh) {
  if (mesh.num_vertices() == 0) return 0.0;
  return (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm();
}

MeshPerturbation perturb_mesh(const TriangleMesh& mesh, const MeshPerturbationOptions& o, std::uint64_t seed) {
  check_options(mesh, o);
  const int nv = mesh.num_vertices();
  const int nf = mesh.num_faces();
  const double diagonal = bounding_box_diagonal(mesh);
  const Eigen::Vector3d low = mesh.vertices.colwise().minCoeff().transpose();
  const Eigen::Vector3d high = mesh.vertices.colwise().maxCoeff().transpose();

  Positions positions = mesh.vertices;
  if (o.noise > 0.0) {
    Draws draws(seed, Stream::kNoise);
    const double sigma = o.noise * diagonal;
    if (o.noise_direction == NoiseDirection::kNormal) {
      const VertexData<Eigen::Vector3d> normals = vertex_normals(mesh);
      for (int v = 0; v < nv; ++v) positions.row(v) += sigma * draws.normal() * normals[v].transpose();
    } else {
      for (int v = 0; v < nv; ++v) positions.row(v) += sigma * draws.normal_vector().transpose();
    }
  }

  // A random order of the faces (Fisher-Yates); the first `removed` go.
  std::vector<int> order(static_cast<std::size_t>(nf));
  std::iota(order.begin(), order.end(), 0);
  const int removed = static_cast<int>(std::lround(o.hole_fraction * nf));
  if (removed > 0) {
    Draws draws(seed, Stream::kHoles);
    for (int i = nf - 1; i > 0; --i) std::swap(order[i], order[draws.below(i + 1)]);
  }
  std::vector<bool> kept(static_cast<std::size_t>(nf), true);
  for (int i = 0; i < removed; ++i) kept[order[i]] = false;

  MeshPerturbation out;
  const int total_vertices = nv + 3 * o.debris_faces + o.stray_vertices;
  out.mesh.vertices.resize(total_vertices, 3);
  out.mesh.vertices.topRows(nv) = positions;
  out.mesh.faces.resize(nf - removed + o.debris_faces, 3);
  std::vector<int> source;
  source.reserve(static_cast<std::size_t>(out.mesh.num_faces()));
  for (int f = 0; f < nf; ++f) {
    if (!kept[f]) continue;
    out.mesh.faces.row(static_cast<int>(source.size())) = mesh.faces.row(f);
    source.push_back(f);
  }

  if (o.debris_faces > 0) {
    Draws draws(seed, Stream::kDebris);
    const double circumradius = o.debris_size * diagonal / std::sqrt(3.0);
    for (int d = 0; d < o.debris_faces; ++d) {
      const Eigen::Vector3d centre = draws.in_box(low, high);
      // A uniformly random plane (a Gaussian vector's direction) and phase in it.
      const Eigen::Vector3d normal = draws.normal_vector().normalized();
      const Eigen::Vector3d u = normal.unitOrthogonal();
      const Eigen::Vector3d w = normal.cross(u);
      const double phase = 2.0 * std::numbers::pi * draws.unit();
      const int first = nv + 3 * d;
      for (int k = 0; k < 3; ++k) {
        const double angle = phase + 2.0 * std::numbers::pi * k / 3.0;
        out.mesh.vertices.row(first + k) =
            (centre + circumradius * (std::cos(angle) * u + std::sin(angle) * w)).transpose();
      }
      out.mesh.faces.row(static_cast<int>(source.size())) << first, first + 1, first + 2;
      source.push_back(-1);
    }
  }

  if (o.stray_vertices > 0) {
    Draws draws(seed, Stream::kStray);
    const int first = nv + 3 * o.debris_faces;
    for (int s = 0; s < o.stray_vertices; ++s) out.mesh.vertices.row(first + s) = draws.in_box(low, high).transpose();
  }
  out.source_face = FaceData<int>(std::move(source));
  return out;
}

}  // namespace patchseg
