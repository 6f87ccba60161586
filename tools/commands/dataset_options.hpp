#pragma once
// How a dataset is read, shared by `dataset` and `evaluate`: its layout, the
// kind of a generic layout's label files, and how edge labels become vertex
// ground truth (host/dataset/dataset_index.hpp, label_transfer.hpp).

#include <CLI/CLI.hpp>

#include <string>

namespace patchseg::tools {

inline void add_dataset_reading_options(CLI::App& command, std::string& layout, std::string& labels,
                                        std::string& vertex_rule) {
  command.add_option("--layout", layout, "Dataset layout: auto, meshcnn, maron or generic")
      ->check(CLI::IsMember({"auto", "meshcnn", "maron", "generic"}))
      ->capture_default_str();
  command.add_option("--labels", labels, "Generic layout: label files per face or per vertex (auto: by line count)")
      ->check(CLI::IsMember({"auto", "face", "vertex"}))
      ->capture_default_str();
  command
      .add_option("--vertex-rule", vertex_rule,
                  "MeshCNN layout: how edge labels become vertex ground truth (face-area or edge-length)")
      ->check(CLI::IsMember({"face-area", "edge-length"}))
      ->capture_default_str();
}

}  // namespace patchseg::tools
