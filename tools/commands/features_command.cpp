// patchseg features MESH --out FILE.npy [--set WCA] [--png FILE --channel NAME]:
// the per-vertex shape descriptors of the mesh's body (pipeline/body_mesh.hpp:
// debris and vertices in no face left out, unit scale) as a float32 .npy
// matrix (a row per vertex of the file, NaN for those the body left out; one
// column per channel, each kind normalized to [0, 1]), written atomically;
// optionally one channel rendered on the body (front and back views side by side).

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>

#include "host/core/error.hpp"
#include "host/descriptors/npy_writer.hpp"
#include "host/descriptors/shape_descriptors.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "host/render/colormap.hpp"
#include "host/render/mesh_renderer.hpp"
#include "host/render/png_writer.hpp"
#include "pipeline/mesh_features.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/descriptor_options.hpp"

namespace patchseg::tools {
namespace {

struct FeaturesArgs {
  std::string mesh;
  std::string out;
  std::string set = "WCA";
  int eigenpairs = SpectrumOptions{}.num_eigenpairs;
  int agd_sources = AgdOptions{}.num_sources;
  std::string normalization = "minmax";
  double clip = NormalizationOptions{}.clip_fraction;
  double curvature_smoothing = CurvatureOptions{}.smoothing_length;
  int curvature_taubin = CurvatureOptions{}.taubin_steps;
  std::string png;
  std::string channel;
};

void render_channel(const TriangleMesh& mesh, const ShapeDescriptors& d, const std::string& channel,
                    const std::string& path) {
  const int c = d.channel_index(channel);
  FaceData<Rgb> colors(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) sum += d.values(mesh.faces(f, k), c);
    colors[f] = viridis(sum / 3.0);
  }
  write_png(render_side_by_side(mesh, colors, front_view(), back_view()), path);
}

std::string channel_help() {
  const auto names = descriptor_channel_names(FeatureSet::parse("SWCA"));
  std::string s = "Channels, in column order (a set keeps this order): ";
  s += names.front() + " .. " + names[25] + " (W: wave kernel signature, 26 energies), ";
  s += "curv_min, curv_max, curv_mean, curv_gauss (C), agd (A), ";
  s += names[31] + " .. " + names.back() + " (S: scale-invariant heat kernel signature). ";
  s += "WCA has 31 channels, SWA 46, SWCA 50. See docs/METHOD.md, \"Shape descriptors\".";
  return s;
}

}  // namespace

void add_features_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "features", "Per-vertex shape descriptors (WKS, curvatures, AGD, SI-HKS) as a float32 .npy matrix");
  cmd->footer(channel_help());
  auto args = std::make_shared<FeaturesArgs>();
  cmd->add_option("mesh", args->mesh, "Mesh file (.obj .off .ply .stl)")->required();
  cmd->add_option("--out", args->out, "Output .npy file: #V x C float32, row-major (written atomically)");
  cmd->add_option("--set", args->set, "Feature set: letters among S (SI-HKS), W (WKS), C (curvatures), A (AGD)")
      ->check(feature_set_check())
      ->capture_default_str();
  cmd->add_option("--eigenpairs", args->eigenpairs, "Laplace-Beltrami eigenpairs for WKS and SI-HKS")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--agd-sources", args->agd_sources,
                  "AGD quadrature sources (farthest-point); 0 = exact, every vertex")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  add_normalization_options(*cmd, args->normalization, args->clip);
  add_curvature_smoothing_option(*cmd, args->curvature_smoothing);
  add_curvature_taubin_option(*cmd, args->curvature_taubin);
  auto* png = cmd->add_option("--png", args->png, "Also render one channel on the mesh to this PNG (front | back)");
  cmd->add_option("--channel", args->channel, "Channel rendered by --png, e.g. agd or wks_03")->needs(png);
  png->needs(cmd->get_option("--channel"));
  cmd->callback([args] {
    if (args->out.empty() && args->png.empty()) throw UsageError("give --out FILE.npy, --png FILE or both");
    if (!args->png.empty()) {
      // Checked before the mesh is read, so a typo costs no computation.
      const auto names = descriptor_channel_names(FeatureSet::parse(args->set));
      if (std::find(names.begin(), names.end(), args->channel) == names.end())
        throw UsageError("--channel " + args->channel + ": the set " + args->set + " has no such channel (it has " +
                         names.front() + " .. " + names.back() + ")");
    }
    ShapeDescriptorOptions options;
    options.feature_set = args->set;
    options.spectrum.num_eigenpairs = args->eigenpairs;
    options.agd.num_sources = args->agd_sources;
    options.normalization.mode = parse_normalization_mode(args->normalization);
    options.normalization.clip_fraction = args->clip;
    options.curvature.smoothing_length = args->curvature_smoothing;
    options.curvature.taubin_steps = args->curvature_taubin;
    const ValidatedMesh mesh = load_mesh(args->mesh);
    const pipeline::MeshFeatures features = pipeline::mesh_features(mesh, options);
    const ShapeDescriptors& d = features.descriptors;
    if (!features.body.counts.complete()) {
      std::cerr << "patchseg: " << args->mesh << ": warning: "
                << pipeline::describe_left_out(features.body.counts, "left without descriptors (NaN rows)") << "\n";
    }
    if (!args->out.empty()) {
      write_npy_float32(args->out, features.rows.data(), static_cast<std::size_t>(features.rows.rows()),
                        static_cast<std::size_t>(features.rows.cols()));
    }
    if (!args->png.empty()) render_channel(features.body.mesh, d, args->channel, args->png);
    std::cerr << "features: " << mesh.input.num_vertices() << " vertices (" << d.values.rows() << " in the body) x "
              << d.num_channels() << " channels (" << FeatureSet::parse(args->set).letters() << ")\n";
  });
}

}  // namespace patchseg::tools
