#pragma once
// One entry point for every per-vertex descriptor channel the network sees:
// 26 WKS, 4 curvatures, AGD (the paper's "WCA", 31 channels) and, for the
// paper's ablation, 19 SI-HKS. Each kind is normalized to [0, 1] on the mesh.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "host/core/stage_timings.hpp"
#include "host/descriptors/average_geodesic_distance.hpp"
#include "host/descriptors/descriptor_normalization.hpp"
#include "host/descriptors/laplacian_spectrum.hpp"
#include "host/descriptors/scale_invariant_hks.hpp"
#include "host/descriptors/vertex_curvatures.hpp"
#include "host/descriptors/wave_kernel_signature.hpp"
#include "host/geometry/surface_geometry.hpp"

namespace patchseg {

// Which descriptor kinds are computed, from the paper's letters: S (SI-HKS),
// W (WKS), C (curvatures), A (AGD). Channels always come in the order
// W, C, A, S whatever the order of the letters.
struct FeatureSet {
  bool sihks = false;
  bool wks = true;
  bool curvature = true;
  bool agd = true;

  // Parses a string of distinct letters among S, W, C, A (case-insensitive),
  // e.g. "WCA", "SWA", "SWCA"; throws patchseg::Error otherwise.
  static FeatureSet parse(std::string_view letters);
  // The canonical letters, in the order S, W, C, A (e.g. "SWCA").
  std::string letters() const;
  bool needs_spectrum() const { return sihks || wks; }
};

// Channel names of a feature set, in matrix column order:
// "wks_00".."wks_25", "curv_min", "curv_max", "curv_mean", "curv_gauss", "agd",
// "sihks_00".."sihks_18" (the counts follow the options).
std::vector<std::string> descriptor_channel_names(const FeatureSet& set, int num_wks = 26, int num_sihks = 19);

struct ShapeDescriptorOptions {
  std::string feature_set = "WCA";
  SpectrumOptions spectrum;
  WksOptions wks;
  SiHksOptions sihks;
  CurvatureOptions curvature;
  AgdOptions agd;
  // Applied to each kind: the WKS block, each curvature channel on its own
  // (k_min, k_max, H and K differ in range and K in units), AGD, the SI-HKS block.
  NormalizationOptions normalization;
  // When false, the raw values (in their units) are returned.
  bool normalize = true;
};

struct ShapeDescriptors {
  // #V by C, row-major: row v holds vertex v's channels, in [0, 1] when normalized.
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> values;
  // C names, one per column.
  std::vector<std::string> channel_names;
  // 1 for vertices with a non-degenerate incident face; the others (isolated
  // vertices, vertices only on degenerate faces) get 0 in every channel and do
  // not take part in the normalization ranges.
  VertexData<unsigned char> valid;

  int num_channels() const { return static_cast<int>(channel_names.size()); }
  // Column of a channel name; throws patchseg::Error naming the known channels.
  int channel_index(std::string_view name) const;
};

// The descriptors of geometry.mesh(); the spectrum, the curvatures and the AGD
// take the topology, corner geometry and Laplace-Beltrami operator from
// `geometry` (one build per option set). With `timings`, the operator and
// its eigenpairs count as Stage::kSpectrum, the AGD as Stage::kAgd and the
// rest as Stage::kDescriptors.
ShapeDescriptors compute_shape_descriptors(const SurfaceGeometry& geometry, const ShapeDescriptorOptions& options = {},
                                           StageTimings* timings = nullptr);
// The one-call form, for a mesh whose geometry no other step shares.
ShapeDescriptors compute_shape_descriptors(const TriangleMesh& mesh, const ShapeDescriptorOptions& options = {});

}  // namespace patchseg
