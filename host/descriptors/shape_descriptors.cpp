#include "host/descriptors/shape_descriptors.hpp"

#include <cctype>
#include <cstdio>
#include <optional>

#include "host/core/error.hpp"

namespace patchseg {
namespace {

std::string indexed_name(const char* prefix, int i) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%s_%02d", prefix, i);
  return buffer;
}

// Normalizes (if asked) and copies `block` into columns [column, column + cols).
void place(const DescriptorBlock& raw, int column, const ShapeDescriptorOptions& options,
           const VertexData<unsigned char>& valid, ShapeDescriptors& out) {
  DescriptorBlock block = raw;
  if (options.normalize) {
    normalize_block(block, valid, options.normalization);
  } else {
    for (Eigen::Index v = 0; v < block.rows(); ++v)
      if (!valid[v]) block.row(v).setZero();
  }
  out.values.middleCols(column, block.cols()) = block.cast<float>();
}

}  // namespace

FeatureSet FeatureSet::parse(std::string_view letters) {
  FeatureSet set{false, false, false, false};
  if (letters.empty()) throw Error("feature set is empty; use letters among S, W, C, A (e.g. WCA)");
  for (char ch : letters) {
    bool* flag = nullptr;
    switch (std::toupper(static_cast<unsigned char>(ch))) {
      case 'S':
        flag = &set.sihks;
        break;
      case 'W':
        flag = &set.wks;
        break;
      case 'C':
        flag = &set.curvature;
        break;
      case 'A':
        flag = &set.agd;
        break;
      default:
        throw Error("feature set '" + std::string(letters) + "': unknown letter '" + std::string(1, ch) +
                    "' (use S, W, C, A)");
    }
    if (*flag) throw Error("feature set '" + std::string(letters) + "': letter '" + std::string(1, ch) + "' repeated");
    *flag = true;
  }
  return set;
}

std::string FeatureSet::letters() const {
  std::string s;
  if (sihks) s += 'S';
  if (wks) s += 'W';
  if (curvature) s += 'C';
  if (agd) s += 'A';
  return s;
}

std::vector<std::string> descriptor_channel_names(const FeatureSet& set, int num_wks, int num_sihks) {
  std::vector<std::string> names;
  if (set.wks)
    for (int i = 0; i < num_wks; ++i) names.push_back(indexed_name("wks", i));
  if (set.curvature)
    for (const char* n : {"curv_min", "curv_max", "curv_mean", "curv_gauss"}) names.emplace_back(n);
  if (set.agd) names.emplace_back("agd");
  if (set.sihks)
    for (int i = 0; i < num_sihks; ++i) names.push_back(indexed_name("sihks", i));
  return names;
}

int ShapeDescriptors::channel_index(std::string_view name) const {
  for (std::size_t i = 0; i < channel_names.size(); ++i)
    if (channel_names[i] == name) return static_cast<int>(i);
  std::string known;
  for (const auto& n : channel_names) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown descriptor channel '" + std::string(name) + "'; this set has: " + known);
}

ShapeDescriptors compute_shape_descriptors(const TriangleMesh& mesh, const ShapeDescriptorOptions& options) {
  const SurfaceGeometry geometry(mesh);
  return compute_shape_descriptors(geometry, options);
}

ShapeDescriptors compute_shape_descriptors(const SurfaceGeometry& geometry, const ShapeDescriptorOptions& options,
                                           StageTimings* timings) {
  StageTimer timer(timings, Stage::kSpectrum);
  const TriangleMesh& mesh = geometry.mesh();
  const FeatureSet set = FeatureSet::parse(options.feature_set);
  const int nv = mesh.num_vertices();
  ShapeDescriptors out;
  out.channel_names = descriptor_channel_names(set, options.wks.num_energies, options.sihks.num_frequencies);
  out.values.setZero(nv, out.num_channels());

  const LaplaceBeltrami& lb = geometry.laplace_beltrami(options.spectrum.operator_options);
  out.valid = VertexData<unsigned char>(nv, 0);
  for (int v = 0; v < nv; ++v) out.valid[v] = !lb.unsupported[v];

  std::optional<LaplacianSpectrum> spectrum;
  if (set.needs_spectrum()) spectrum = laplacian_spectrum(lb, options.spectrum);
  timer.next(Stage::kDescriptors);

  int column = 0;
  if (set.wks) {
    const DescriptorBlock wks = wave_kernel_signature(*spectrum, options.wks);
    place(wks, column, options, out.valid, out);
    column += static_cast<int>(wks.cols());
  }
  if (set.curvature) {
    const VertexCurvatures c = vertex_curvatures(geometry, options.curvature);
    for (const VertexData<double>* channel : {&c.minimal, &c.maximal, &c.mean, &c.gaussian}) {
      DescriptorBlock block = Eigen::Map<const Eigen::VectorXd>(channel->data(), nv);
      place(block, column++, options, out.valid, out);
    }
  }
  if (set.agd) {
    timer.next(Stage::kAgd);
    const AverageGeodesicDistance agd = average_geodesic_distance(geometry, options.agd);
    timer.next(Stage::kDescriptors);
    DescriptorBlock block = Eigen::Map<const Eigen::VectorXd>(agd.distance.data(), nv);
    place(block, column++, options, out.valid, out);
  }
  if (set.sihks) {
    const DescriptorBlock s = scale_invariant_hks(*spectrum, options.sihks);
    place(s, column, options, out.valid, out);
    column += static_cast<int>(s.cols());
  }
  return out;
}

}  // namespace patchseg
