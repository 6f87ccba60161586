#include "pipeline/refiner_inputs.hpp"

#include <cmath>

#include "host/core/error.hpp"
#include "host/descriptors/laplacian_spectrum.hpp"
#include "host/geometry/surface_geometry.hpp"

namespace patchseg::pipeline {

nlohmann::json to_json(const RefinerInputOptions& o) {
  return {{"eigenpairs", o.eigenpairs}, {"descriptors", o.descriptors}, {"classes", o.classes}};
}

RefinerInputOptions refiner_input_options(const nlohmann::json& j) {
  try {
    RefinerInputOptions o;
    o.eigenpairs = j.at("eigenpairs").get<int>();
    o.descriptors = j.at("descriptors").get<std::string>();
    o.classes = j.at("classes").get<int>();
    return o;
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("refiner inputs: ") + e.what());
  }
}

int refiner_feature_count(const RefinerInputOptions& options) {
  if (options.descriptors.empty()) return options.classes;
  return options.classes + static_cast<int>(descriptor_channel_names(FeatureSet::parse(options.descriptors)).size());
}

RefinerInputs refiner_inputs(const TriangleMesh& body, const VertexProbabilities& probabilities,
                             const RefinerInputOptions& options) {
  const int n = body.num_vertices();
  if (probabilities.rows() != static_cast<std::size_t>(n) || probabilities.classes() != options.classes) {
    throw Error("refiner inputs: " + std::to_string(probabilities.rows()) + " rows of " +
                std::to_string(probabilities.classes()) + " probabilities for a body of " + std::to_string(n) +
                " vertices and " + std::to_string(options.classes) + " classes");
  }
  const SurfaceGeometry geometry(body);
  ShapeDescriptorOptions descriptor_options;
  SpectrumOptions spectrum_options = descriptor_options.spectrum;
  spectrum_options.num_eigenpairs = std::min(options.eigenpairs, n);
  const LaplacianSpectrum spectrum =
      laplacian_spectrum(geometry.laplace_beltrami(spectrum_options.operator_options), spectrum_options);

  RefinerInputs in;
  in.vertices = n;
  in.features = refiner_feature_count(options);
  in.eigenpairs = static_cast<int>(spectrum.eigenvalues.size());
  // To unit area: M' = M / A, lambda' = A lambda, Phi' = sqrt(A) Phi keeps Phi'^T M' Phi' = I.
  double area = 0.0;
  for (int v = 0; v < n; ++v) area += spectrum.laplacian.mass[v];
  in.mass.resize(n);
  for (int v = 0; v < n; ++v) in.mass[v] = static_cast<float>(spectrum.laplacian.mass[v] / area);
  in.eigenvalues.resize(in.eigenpairs);
  for (int k = 0; k < in.eigenpairs; ++k)
    in.eigenvalues[k] = static_cast<float>(std::max(spectrum.eigenvalues[k], 0.0) * area);
  const double basis_scale = std::sqrt(area);
  in.basis.resize(static_cast<std::size_t>(n) * in.eigenpairs);
  for (int v = 0; v < n; ++v)
    for (int k = 0; k < in.eigenpairs; ++k)
      in.basis[static_cast<std::size_t>(v) * in.eigenpairs + k] =
          static_cast<float>(spectrum.eigenvectors(v, k) * basis_scale);

  in.values.resize(static_cast<std::size_t>(n) * in.features);
  for (int v = 0; v < n; ++v)
    std::copy_n(probabilities.row(v), options.classes, in.values.data() + static_cast<std::size_t>(v) * in.features);
  if (!options.descriptors.empty()) {
    descriptor_options.feature_set = options.descriptors;
    const ShapeDescriptors descriptors = compute_shape_descriptors(geometry, descriptor_options);
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < descriptors.num_channels(); ++c)
        in.values[static_cast<std::size_t>(v) * in.features + options.classes + c] = descriptors.values(v, c);
  }
  return in;
}

}  // namespace patchseg::pipeline
