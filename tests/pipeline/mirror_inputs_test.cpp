#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "host/mesh/mannequin.hpp"
#include "host/raster/reference_raster.hpp"
#include "pipeline/mesh_inputs.hpp"

using namespace patchseg;
using namespace patchseg::pipeline;

namespace {

std::vector<float> raster(const MeshInputs& inputs, const GridMaps& grids) {
  const auto& d = inputs.descriptors.values;  // row-major, as the rasterizer reads it
  return reference_raster(grids, std::span<const float>(d.data(), static_cast<std::size_t>(d.size())),
                          static_cast<int>(d.cols()));
}

// Grids of `a` and `b` whose rasterized values agree within 1e-3 everywhere.
int matching_grids(const std::vector<float>& a, const std::vector<float>& b, int grids) {
  const std::size_t per_grid = a.size() / static_cast<std::size_t>(grids);
  int matching = 0;
  for (std::size_t g = 0; g < static_cast<std::size_t>(grids); ++g) {
    double diff = 0.0;
    for (std::size_t k = g * per_grid; k < (g + 1) * per_grid; ++k)
      diff = std::max(diff, std::abs(static_cast<double>(a[k]) - b[k]));
    matching += diff < 1e-3;
  }
  return matching;
}

}  // namespace

// A mirrored body is a body with the same parts: its network input should be
// the mirrored input, or the classifier sees left and right differently.
TEST_CASE("the inputs of a mirrored mesh are the mirrored inputs", "[pipeline]") {
  const Mannequin figure = make_mannequin({.seed = 3, .cell_size = 0.07});
  TriangleMesh mirrored = figure.mesh;
  mirrored.vertices.col(0) *= -1.0;
  mirrored.faces.col(1).swap(mirrored.faces.col(2));  // normals stay outward

  MeshInputOptions options;
  options.descriptors.spectrum.num_eigenpairs = 40;
  options.descriptors.agd.num_sources = 8;
  options.grids.patch.area_divisor = 50;
  options.grids.grid.resolution = 16;
  for (const FlowAngleReference reference : {FlowAngleReference::kWedgeCentre, FlowAngleReference::kFirstEdge}) {
    options.grids.alignment.angle_reference = reference;
    const MeshInputs original = compute_mesh_inputs(figure.mesh, options);
    const MeshInputs reflected = compute_mesh_inputs(mirrored, options);
    // Descriptors are intrinsic (and orientation-aware): the same per vertex.
    REQUIRE((original.descriptors.values - reflected.descriptors.values).cwiseAbs().maxCoeff() < 1e-5f);
    const int n = original.grids.num_grids;
    std::vector<float> flipped = raster(original, original.grids);
    mirror_raster_rows(flipped, static_cast<int>(original.descriptors.values.cols()), original.grids.resolution,
                       std::vector<std::int32_t>(n, 1));
    const int mirror_matches = matching_grids(raster(reflected, reflected.grids), flipped, n);
    const int plain_matches = matching_grids(raster(reflected, reflected.grids), raster(original, original.grids), n);
    INFO((reference == FlowAngleReference::kWedgeCentre ? "wedge centre" : "first edge")
         << ": " << mirror_matches << " of " << n << " grids mirror, " << plain_matches << " equal unmirrored");
    CHECK(plain_matches < n / 10);  // the grids are not symmetric by themselves
    if (reference == FlowAngleReference::kWedgeCentre) {
      CHECK(mirror_matches == n);
    } else {
      CHECK(mirror_matches < n * 9 / 10);  // the fan order turns some grids by the angle deficit
    }
  }
}
