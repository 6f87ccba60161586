#pragma once
// The classification options shared by `segment` and `evaluate --model`
// (pipeline::SegmentOptions).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <string>
#include <vector>

#include "pipeline/segmenter.hpp"

namespace patchseg::tools {

// "1500" or "1500,3000": simplification budgets, each 0 (never simplify) or
// at least 4 vertices; throws std::invalid_argument naming a bad one.
inline std::vector<int> parse_budget_list(const std::string& list) {
  std::vector<int> budgets;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string item = list.substr(begin, end - begin);
    int budget = -1;
    const auto [rest, error] = std::from_chars(item.data(), item.data() + item.size(), budget);
    if (item.empty() || error != std::errc() || rest != item.data() + item.size() || budget < 0 ||
        (budget > 0 && budget < 4))
      throw std::invalid_argument("'" + item + "' is not a vertex budget (0, or a whole number of at least 4)");
    budgets.push_back(budget);
    if (end == list.size()) return budgets;
    begin = end + 1;
  }
}

inline void add_classification_options(CLI::App& command, pipeline::SegmentOptions& options) {
  command
      .add_option_function<std::string>(
          "--max-vertices",
          [&options](const std::string& list) {
            const std::vector<int> budgets = parse_budget_list(list);
            options.max_vertices = budgets.front();
            options.more_max_vertices.assign(budgets.begin() + 1, budgets.end());
          },
          "Classify larger meshes on a simplification to this many vertices, every vertex taking the "
          "probabilities of the one it collapsed into (0: never simplify; time and memory then grow with "
          "the square of the vertex count); several budgets, comma-separated (1500,3000), average their "
          "probabilities")
      ->check(CLI::Validator(
          [](std::string& list) {
            try {
              parse_budget_list(list);
              return std::string();
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
          },
          "N[,N...]"))
      ->default_str(std::to_string(options.max_vertices));
  command
      .add_option_function<std::string>(
          "--raster", [&options](const std::string& name) { options.grid_cells = pipeline::parse_grid_cells_on(name); },
          "Where each grid's cells (the triangle and barycentric weights under each cell centre) are found once "
          "its patch is mapped: on the host, or on the OpenCL device (device: bit-equal, needs cl_khr_fp64; "
          "3x slower than the host on PoCL's CPU device, bench_raster cells, so worth trying only on a GPU)")
      ->check(CLI::IsMember({"host", "device"}))
      ->default_str(pipeline::to_string(options.grid_cells));
  command
      .add_option("--smoothing", options.smoothing_iterations,
                  "Iterations of smoothing the vertex probabilities over the mesh's edges before taking labels "
                  "(each: half a vertex's own, half its neighbours' mean; 0: plain per-vertex argmax)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  command
      .add_option("--prior-exponent", options.prior_exponent,
                  "Reweight the vertex probabilities by the mesh's part proportions (their mean over its "
                  "vertices) raised to this power before smoothing: the network was trained on as many samples "
                  "of every part, a body is a third torso (0: the network's probabilities as they are, 1: the "
                  "full Bayes correction)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  command
      .add_option_function<std::string>(
          "--face-vote", [&options](const std::string& name) { options.face_vote = parse_face_vote(name); },
          "How faces get their labels: the part of the largest mean probability over the three corners, "
          "smoothed over the faces around (probability), or the paper's majority of the corners' labels "
          "(majority, three-way ties by --tie-break)")
      ->check(CLI::IsMember({"probability", "majority"}))
      ->default_str(to_string(options.face_vote));
  command
      .add_option("--face-smoothing", options.face_smoothing_iterations,
                  "Iterations of smoothing the face probabilities over the faces across each edge, weighted by "
                  "its length, before taking the face labels (--face-vote probability; 0: each face by its "
                  "corners alone)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  command
      .add_option_function<std::string>(
          "--mirror", [&options](const std::string& name) { options.mirror = nn::parse_test_time_mirror(name); },
          "Classify each vertex's grid alone (off) or average it with its mirror image across the flow "
          "direction (average: left and right limbs are mirror images; twice the inference time)")
      ->check(CLI::IsMember({"off", "average"}))
      ->default_str(nn::to_string(options.mirror));
  command.add_option_function<std::string>(
      "--part-graph", [&options](const std::string& path) { options.part_boundaries = PartBoundaryCosts::read(path); },
      "Label the faces on the body's part graph, boundaries weighed by the costs in FILE (patchseg dataset "
      "--part-boundaries; docs/METHOD.md, \"The part graph\"; with --face-vote probability)");
  command
      .add_option("--part-graph-weight", options.part_graph.boundary_weight,
                  "With --part-graph: the weight of the boundaries against the probabilities (0: the most "
                  "probable labels)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  command.add_option_function<std::string>(
      "--refiner",
      [&options](const std::string& path) {
        pipeline::check_refiner_file(path);
        options.refiner = path;
      },
      "Refine the vertex probabilities over the whole body with this network (patchseg refine train; "
      "docs/METHOD.md, \"The global refinement\") after the smoothing, before the face labels and "
      "--part-graph; off by default");
}

}  // namespace patchseg::tools
