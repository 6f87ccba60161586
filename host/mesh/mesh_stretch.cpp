#include "host/mesh/mesh_stretch.hpp"

#include <random>

#include "host/core/error.hpp"
#include "host/core/fnv1a.hpp"

namespace patchseg {

Eigen::Vector3d stretch_factors(const std::string& mesh_name, double amount, std::uint64_t seed) {
  if (!(amount >= 0.0 && amount <= 0.9)) {
    throw Error("the stretch amount must lie in [0, 0.9], not " + std::to_string(amount));
  }
  std::mt19937_64 engine(fnv1a64(mesh_name.data(), mesh_name.size(), fnv1a64(&seed, sizeof seed)));
  Eigen::Vector3d factors;
  for (int axis = 0; axis < 3; ++axis) {
    // The top 53 bits as a double in [0, 1): the same on every standard library.
    const double unit = static_cast<double>(engine() >> 11) * 0x1.0p-53;
    factors[axis] = 1.0 + amount * (2.0 * unit - 1.0);
  }
  return factors;
}

TriangleMesh stretch_mesh(const TriangleMesh& mesh, const Eigen::Vector3d& factors) {
  TriangleMesh stretched = mesh;
  stretched.vertices = mesh.vertices * factors.asDiagonal();
  return stretched;
}

}  // namespace patchseg
