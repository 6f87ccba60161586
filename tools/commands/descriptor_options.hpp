#pragma once
// The descriptor options shared by `features` and `preprocess` (see
// host/descriptors/descriptor_normalization.hpp, vertex_curvatures.hpp and
// docs/METHOD.md, "Normalization" and "Curvatures").

#include <CLI/CLI.hpp>

#include <string>

#include "host/core/error.hpp"
#include "host/descriptors/shape_descriptors.hpp"

namespace patchseg::tools {

// A descriptor set's letters (S, W, C, A), checked while the command line is
// parsed, so a bad set is a usage error before any file is read.
inline CLI::Validator feature_set_check() {
  return CLI::Validator(
      [](std::string& letters) -> std::string {
        try {
          FeatureSet::parse(letters);
          return {};
        } catch (const Error& e) {
          return e.what();
        }
      },
      "LETTERS");
}

inline void add_normalization_options(CLI::App& command, std::string& mode, double& clip_fraction) {
  command
      .add_option("--normalization", mode,
                  "Per-kind descriptor normalization: minmax (the paper's) or robust "
                  "(0.5 + 0.5 tanh((x - median) / IQR))")
      ->check(CLI::IsMember({"minmax", "robust"}))
      ->capture_default_str();
  command
      .add_option("--clip", clip_fraction,
                  "minmax only: fraction clipped at each tail of every kind first (0 = plain min-max)")
      ->check(CLI::Range(0.0, 0.49))
      ->capture_default_str();
}

inline void add_curvature_smoothing_option(CLI::App& command, double& smoothing_length) {
  command
      .add_option("--curvature-smoothing", smoothing_length,
                  "Diffuse the four curvatures over this fraction of sqrt(surface area) (0: the one-ring values)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
}

inline void add_curvature_taubin_option(CLI::App& command, int& steps) {
  command
      .add_option("--curvature-taubin", steps,
                  "Taubin smoothing steps on the positions the curvatures are computed from (damps scan noise; 0: "
                  "the positions as given)")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
}

inline void add_taubin_option(CLI::App& command, int& steps) {
  command
      .add_option("--taubin", steps,
                  "Taubin smoothing steps on the mesh's positions before every input (damps scan noise; 0: the "
                  "mesh as given)")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
}

}  // namespace patchseg::tools
