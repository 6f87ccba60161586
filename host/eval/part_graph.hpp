#pragma once
// The body's part graph: which parts may share a boundary (head - torso;
// torso - upper arm - lower arm - hand; torso - upper leg - lower leg -
// foot). A patch sees about 6% of the surface, so the network can label a
// whole region with a part that nothing around it may touch (a head's back
// as torso inside the head, a hand as foot at the end of an arm); these
// functions measure such islands and label the faces so that the network's
// probabilities are weighed against the boundaries they would draw
// (docs/METHOD.md, "The part graph").
//
// Face labels are 1..classes; 0 (unlabelled) is left out everywhere.

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "host/mesh/class_probabilities.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

// Which labels may share a boundary.
class PartGraph {
 public:
  explicit PartGraph(int classes);
  int classes() const { return classes_; }
  void connect(int a, int b);          // labels 1..classes
  bool may_touch(int a, int b) const;  // a == b is always allowed
  static PartGraph body();             // the eight parts of the benchmark (host/dataset/body_part_label.hpp)

 private:
  int classes_;
  std::vector<char> adjacent_;
};

// A connected set of faces (across edges) of one label.
struct LabelIsland {
  int label = 0;
  int faces = 0;
  double area = 0.0;
  // Its neighbours across its border: none of their labels may touch its own
  // (an island without neighbours, a whole component, is never impossible).
  bool impossible = false;
};

// labels  one per face of mesh (0: unlabelled, in no island)
std::vector<LabelIsland> label_islands(const TriangleMesh& mesh, const FaceData<int>& labels, const PartGraph& graph);

// Sum of the areas of the impossible islands over the mesh's area (0..1).
double impossible_island_share(const TriangleMesh& mesh, const FaceData<int>& labels, const PartGraph& graph);

// What a boundary between two parts costs, learned from labelled meshes: for
// a != b, 1 + log((N + 1) / (n_ab + 1)), N the meshes counted and n_ab those
// in which a and b share an edge. A boundary every body has costs 1, one no
// training body has log(N + 1) more; the same label costs 0. A semimetric,
// which the swap moves below need.
class PartBoundaryCosts {
 public:
  explicit PartBoundaryCosts(int classes);
  int classes() const { return classes_; }
  int meshes() const { return meshes_; }
  // Counts the label pairs that share an edge of mesh. Throws patchseg::Error
  // on a label count or a label outside 0..classes.
  void add(const TriangleMesh& mesh, const FaceData<int>& labels);
  double operator()(int a, int b) const;  // labels 1..classes

  nlohmann::json to_json() const;
  // Throws patchseg::Error naming what is wrong with the record.
  static PartBoundaryCosts from_json(const nlohmann::json& record);
  // The JSON file `patchseg dataset --part-boundaries` writes; throws
  // InputError naming it when it cannot be read or holds no such record.
  static PartBoundaryCosts read(const std::string& path);

 private:
  int classes_;
  int meshes_ = 0;
  std::vector<int> meshes_with_boundary_;  // classes x classes, symmetric
};

struct PartGraphLabellingOptions {
  // Weight of the boundaries against the probabilities: each face costs
  // -log p(label) times its area over the mean face area, each edge between
  // two labels its cost times its length over the mean edge length, times this.
  double boundary_weight = 1.0;
  int max_sweeps = 8;  // rounds over every pair of labels; it stops earlier once a round changes nothing
};

// The face labels of least cost: alpha-beta swap moves (Boykov, Veksler and
// Zabih 2001), each an exact minimum cut over the faces of two labels, from
// the most probable labels. Throws patchseg::Error on a row count or class
// count that does not match.
FaceData<int> label_faces_on_part_graph(const TriangleMesh& mesh, const FaceProbabilities& probabilities,
                                        const PartBoundaryCosts& costs, const PartGraphLabellingOptions& options);

}  // namespace patchseg
