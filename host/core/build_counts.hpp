#pragma once
// Process-wide counts of the costly per-mesh builds (topology, triangle corner
// geometry, Laplace-Beltrami operator), so that a test can check that a step
// builds each of them once per mesh rather than trusting that it does. The
// counters are atomic: builds on several threads are all counted.

#include <atomic>
#include <cstdint>

namespace patchseg {

enum class BuildKind {
  kTopology,         // build_topology (host/mesh/mesh_topology.hpp)
  kCornerGeometry,   // compute_corner_geometry (host/geometry/triangle_corner_geometry.hpp)
  kLaplaceBeltrami,  // laplace_beltrami of a mesh (host/geometry/laplace_beltrami.hpp)
};

namespace detail {
inline std::atomic<std::int64_t> build_counters[3];
}  // namespace detail

// Called by the builders named above, once per build.
inline void record_build(BuildKind kind) {
  detail::build_counters[static_cast<int>(kind)].fetch_add(1, std::memory_order_relaxed);
}

// Builds of `kind` since the process started.
inline std::int64_t build_count(BuildKind kind) {
  return detail::build_counters[static_cast<int>(kind)].load(std::memory_order_relaxed);
}

}  // namespace patchseg
