#include "host/eval/part_graph.hpp"

#include <maxflow.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>

#include "host/core/error.hpp"
#include "host/dataset/body_part_label.hpp"
#include "host/eval/face_neighbours.hpp"
#include "host/mesh/mesh_geometry.hpp"

namespace patchseg {
namespace {

void check_classes(int classes) {
  if (classes < 1) throw Error("a part graph needs at least one label, not " + std::to_string(classes));
}

void check_labels(const TriangleMesh& mesh, const FaceData<int>& labels, int classes) {
  if (labels.size() != static_cast<std::size_t>(mesh.num_faces()))
    throw Error(std::to_string(labels.size()) + " face labels for " + std::to_string(mesh.num_faces()) + " faces");
  for (std::size_t f = 0; f < labels.size(); ++f)
    if (labels[f] < 0 || labels[f] > classes)
      throw Error("face " + std::to_string(f) + " has label " + std::to_string(labels[f]) + ", not one of 0.." +
                  std::to_string(classes));
}

// The cost of the labelling: each face's data cost plus, once per pair of
// faces across an edge, the weighted boundary cost of their labels.
struct LabellingEnergy {
  const FaceNeighbours& neighbours;
  const std::vector<double>& data_cost;  // faces x classes
  std::vector<double> edge_weight;       // parallel to neighbours.faces.values
  const PartBoundaryCosts& costs;
  int classes;

  double data(int f, int label) const {
    return data_cost[static_cast<std::size_t>(f) * classes + static_cast<std::size_t>(label - 1)];
  }
  double total(const FaceData<int>& labels) const {
    double sum = 0.0;
    for (int f = 0; f < static_cast<int>(labels.size()); ++f) {
      sum += data(f, labels[f]);
      for (int k = neighbours.faces.offsets[f]; k < neighbours.faces.offsets[f + 1]; ++k) {
        const int g = neighbours.faces.values[k];
        if (g > f) sum += edge_weight[static_cast<std::size_t>(k)] * costs(labels[f], labels[g]);
      }
    }
    return sum;
  }
};

// The best relabelling of the faces labelled alpha or beta among the two
// (an exact minimum cut: the pairwise cost between two such faces is 0 or
// cost(alpha, beta), which is submodular). Returns whether a label changed.
bool swap_move(const LabellingEnergy& energy, int alpha, int beta, FaceData<int>& labels) {
  const int nf = static_cast<int>(labels.size());
  std::vector<int> node(static_cast<std::size_t>(nf), -1);
  int nodes = 0, edges = 0;
  for (int f = 0; f < nf; ++f)
    if (labels[f] == alpha || labels[f] == beta) node[static_cast<std::size_t>(f)] = nodes++;
  if (nodes == 0) return false;
  for (int f = 0; f < nf; ++f)
    if (node[static_cast<std::size_t>(f)] >= 0)
      for (int k = energy.neighbours.faces.offsets[f]; k < energy.neighbours.faces.offsets[f + 1]; ++k)
        if (node[static_cast<std::size_t>(energy.neighbours.faces.values[k])] >= 0) ++edges;
  using Graph = maxflow::Graph_DDD;
  auto graph = std::make_unique<Graph>(nodes, std::max(edges, 1));
  graph->add_node(nodes);
  const double between = energy.costs(alpha, beta);
  for (int f = 0; f < nf; ++f) {
    const int i = node[static_cast<std::size_t>(f)];
    if (i < 0) continue;
    // Source side is alpha: the source capacity is paid when f takes beta.
    double cost_alpha = energy.data(f, alpha), cost_beta = energy.data(f, beta);
    for (int k = energy.neighbours.faces.offsets[f]; k < energy.neighbours.faces.offsets[f + 1]; ++k) {
      const int g = energy.neighbours.faces.values[k];
      const double w = energy.edge_weight[static_cast<std::size_t>(k)];
      const int j = node[static_cast<std::size_t>(g)];
      if (j < 0) {
        cost_alpha += w * energy.costs(alpha, labels[g]);
        cost_beta += w * energy.costs(beta, labels[g]);
      } else if (g > f) {
        graph->add_edge(i, j, w * between, w * between);
      }
    }
    graph->add_tweights(i, cost_beta, cost_alpha);
  }
  graph->maxflow();
  FaceData<int> proposal = labels;
  bool changed = false;
  for (int f = 0; f < nf; ++f) {
    const int i = node[static_cast<std::size_t>(f)];
    if (i < 0) continue;
    proposal[f] = graph->what_segment(i) == Graph::SOURCE ? alpha : beta;
    changed |= proposal[f] != labels[f];
  }
  // The cut is exact; comparing the totals only guards a tie from cycling.
  if (!changed || energy.total(proposal) >= energy.total(labels)) return false;
  labels = std::move(proposal);
  return true;
}

}  // namespace

PartGraph::PartGraph(int classes) : classes_(classes) {
  check_classes(classes);
  adjacent_.assign(static_cast<std::size_t>(classes) * classes, 0);
}

void PartGraph::connect(int a, int b) {
  if (a < 1 || a > classes_ || b < 1 || b > classes_)
    throw Error("part graph: labels " + std::to_string(a) + " and " + std::to_string(b) + " are not both in 1.." +
                std::to_string(classes_));
  adjacent_[static_cast<std::size_t>(a - 1) * classes_ + (b - 1)] = 1;
  adjacent_[static_cast<std::size_t>(b - 1) * classes_ + (a - 1)] = 1;
}

bool PartGraph::may_touch(int a, int b) const {
  return a == b || adjacent_[static_cast<std::size_t>(a - 1) * classes_ + (b - 1)] != 0;
}

PartGraph PartGraph::body() {
  enum { kHead = 1, kHand, kLowerArm, kUpperArm, kTorso, kUpperLeg, kLowerLeg, kFoot };
  PartGraph graph(kNumBodyParts);
  graph.connect(kHead, kTorso);
  graph.connect(kTorso, kUpperArm);
  graph.connect(kUpperArm, kLowerArm);
  graph.connect(kLowerArm, kHand);
  graph.connect(kTorso, kUpperLeg);
  graph.connect(kUpperLeg, kLowerLeg);
  graph.connect(kLowerLeg, kFoot);
  return graph;
}

std::vector<LabelIsland> label_islands(const TriangleMesh& mesh, const FaceData<int>& labels, const PartGraph& graph) {
  check_labels(mesh, labels, graph.classes());
  const FaceNeighbours neighbours = face_neighbours(mesh);
  const FaceData<double> areas = face_areas(mesh);
  const int nf = mesh.num_faces();
  std::vector<int> island_of(static_cast<std::size_t>(nf), -1);
  std::vector<LabelIsland> islands;
  std::vector<int> stack;
  for (int seed = 0; seed < nf; ++seed) {
    if (labels[seed] == kUnlabelled || island_of[static_cast<std::size_t>(seed)] >= 0) continue;
    LabelIsland island;
    island.label = labels[seed];
    bool touches_allowed = false, touches_any = false;
    const int id = static_cast<int>(islands.size());
    island_of[static_cast<std::size_t>(seed)] = id;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      ++island.faces;
      island.area += areas[f];
      for (const int* g = neighbours.faces.row_begin(f); g != neighbours.faces.row_end(f); ++g) {
        const int other = labels[*g];
        if (other == kUnlabelled) continue;
        if (other != island.label) {
          touches_any = true;
          touches_allowed |= graph.may_touch(island.label, other);
        } else if (island_of[static_cast<std::size_t>(*g)] < 0) {
          island_of[static_cast<std::size_t>(*g)] = id;
          stack.push_back(*g);
        }
      }
    }
    island.impossible = touches_any && !touches_allowed;
    islands.push_back(island);
  }
  return islands;
}

double impossible_island_share(const TriangleMesh& mesh, const FaceData<int>& labels, const PartGraph& graph) {
  const FaceData<double> areas = face_areas(mesh);
  const double total = std::accumulate(areas.values().begin(), areas.values().end(), 0.0);
  double impossible = 0.0;
  for (const LabelIsland& island : label_islands(mesh, labels, graph))
    if (island.impossible) impossible += island.area;
  return total > 0.0 ? impossible / total : 0.0;
}

PartBoundaryCosts::PartBoundaryCosts(int classes) : classes_(classes) {
  check_classes(classes);
  meshes_with_boundary_.assign(static_cast<std::size_t>(classes) * classes, 0);
}

void PartBoundaryCosts::add(const TriangleMesh& mesh, const FaceData<int>& labels) {
  check_labels(mesh, labels, classes_);
  const FaceNeighbours neighbours = face_neighbours(mesh);
  std::vector<char> seen(meshes_with_boundary_.size(), 0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (const int* g = neighbours.faces.row_begin(f); g != neighbours.faces.row_end(f); ++g) {
      const int a = labels[f], b = labels[*g];
      if (a != kUnlabelled && b != kUnlabelled && a != b)
        seen[static_cast<std::size_t>(a - 1) * classes_ + (b - 1)] = 1;
    }
  for (std::size_t k = 0; k < seen.size(); ++k) meshes_with_boundary_[k] += seen[k];
  ++meshes_;
}

double PartBoundaryCosts::operator()(int a, int b) const {
  if (a == b) return 0.0;
  const int n = meshes_with_boundary_[static_cast<std::size_t>(a - 1) * classes_ + (b - 1)];
  return 1.0 + std::log((meshes_ + 1.0) / (n + 1.0));
}

nlohmann::json PartBoundaryCosts::to_json() const {
  return {{"classes", classes_}, {"meshes", meshes_}, {"meshes_with_boundary", meshes_with_boundary_}};
}

PartBoundaryCosts PartBoundaryCosts::from_json(const nlohmann::json& record) {
  try {
    PartBoundaryCosts costs(record.at("classes").get<int>());
    costs.meshes_ = record.at("meshes").get<int>();
    const auto counts = record.at("meshes_with_boundary").get<std::vector<int>>();
    if (counts.size() != costs.meshes_with_boundary_.size())
      throw Error("meshes_with_boundary holds " + std::to_string(counts.size()) +
                  " counts, not classes x classes = " + std::to_string(costs.meshes_with_boundary_.size()));
    for (std::size_t k = 0; k < counts.size(); ++k) {
      const std::size_t a = k / costs.classes_, b = k % costs.classes_;
      if (counts[k] < 0 || counts[k] > costs.meshes_ || counts[k] != counts[b * costs.classes_ + a])
        throw Error("meshes_with_boundary is not a symmetric table of counts in 0..meshes");
    }
    if (costs.meshes_ < 0) throw Error("meshes is negative");
    costs.meshes_with_boundary_ = counts;
    return costs;
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("part boundary costs: ") + e.what());
  }
}

PartBoundaryCosts PartBoundaryCosts::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the part boundaries");
  try {
    return from_json(nlohmann::json::parse(in));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not a part-boundaries record (JSON): ") + e.what());
  } catch (const Error& e) {
    throw InputError(path, e.what());
  }
}

FaceData<int> label_faces_on_part_graph(const TriangleMesh& mesh, const FaceProbabilities& probabilities,
                                        const PartBoundaryCosts& costs, const PartGraphLabellingOptions& options) {
  const int nf = mesh.num_faces(), classes = costs.classes();
  if (probabilities.rows() != static_cast<std::size_t>(nf) || probabilities.classes() != classes)
    throw Error("part-graph labelling: " + std::to_string(probabilities.rows()) + " rows of " +
                std::to_string(probabilities.classes()) + " probabilities for " + std::to_string(nf) + " faces of " +
                std::to_string(classes) + " parts");
  if (!(options.boundary_weight >= 0.0)) throw Error("part-graph labelling: the boundary weight must be >= 0");
  FaceData<int> labels(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) labels[f] = probabilities.argmax(static_cast<std::size_t>(f)) + 1;
  if (nf == 0) return labels;

  const FaceData<double> areas = face_areas(mesh);
  const double mean_area = std::accumulate(areas.values().begin(), areas.values().end(), 0.0) / nf;
  const FaceNeighbours neighbours = face_neighbours(mesh);
  const double mean_length = neighbours.edge_lengths.empty() ? 1.0
                                                             : std::accumulate(neighbours.edge_lengths.begin(),
                                                                               neighbours.edge_lengths.end(), 0.0) /
                                                                   static_cast<double>(neighbours.edge_lengths.size());
  if (!(mean_area > 0.0) || !(mean_length > 0.0)) return labels;  // no surface to weigh

  // The floor keeps a zero probability a finite cost, far above any boundary.
  constexpr double kProbabilityFloor = 1e-6;
  std::vector<double> data_cost(static_cast<std::size_t>(nf) * classes);
  for (int f = 0; f < nf; ++f) {
    const float* p = probabilities.row(static_cast<std::size_t>(f));
    for (int c = 0; c < classes; ++c)
      data_cost[static_cast<std::size_t>(f) * classes + c] =
          areas[f] / mean_area * -std::log(std::max(static_cast<double>(p[c]), kProbabilityFloor));
  }
  LabellingEnergy energy{neighbours, data_cost, {}, costs, classes};
  energy.edge_weight.resize(neighbours.edge_lengths.size());
  for (std::size_t k = 0; k < energy.edge_weight.size(); ++k)
    energy.edge_weight[k] = options.boundary_weight * neighbours.edge_lengths[k] / mean_length;

  for (int sweep = 0; sweep < options.max_sweeps; ++sweep) {
    bool changed = false;
    for (int alpha = 1; alpha <= classes; ++alpha)
      for (int beta = alpha + 1; beta <= classes; ++beta) changed |= swap_move(energy, alpha, beta, labels);
    if (!changed) break;
  }
  return labels;
}

}  // namespace patchseg
