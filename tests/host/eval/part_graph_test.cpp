#include "host/eval/part_graph.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "host/core/error.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_primitives.hpp"

using namespace patchseg;

namespace {

constexpr int kHead = 1, kHand = 2, kTorso = 5, kFoot = 8;

// The centroid of face f.
Eigen::RowVector3d part_graph_centroid(const TriangleMesh& mesh, int f) {
  return (mesh.vertex(mesh.faces(f, 0)) + mesh.vertex(mesh.faces(f, 1)) + mesh.vertex(mesh.faces(f, 2))) / 3.0;
}

// On a 12 x 12 grid of the unit square: head left of x = 0.25, torso right
// of it, and a foot square in the torso's middle.
FaceData<int> head_torso_foot_labels(const TriangleMesh& mesh) {
  FaceData<int> labels(static_cast<std::size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::RowVector3d c = part_graph_centroid(mesh, f);
    const bool in_square = c.x() > 0.5 && c.x() < 0.75 && c.y() > 0.5 && c.y() < 0.75;
    labels[f] = c.x() < 0.25 ? kHead : in_square ? kFoot : kTorso;
  }
  return labels;
}

// Probabilities of `sure` for each face's label, the rest (less 0.001 for
// each other part) for its rival where that differs.
FaceProbabilities favouring(const FaceData<int>& labels, const FaceData<int>& rival, double sure) {
  FaceProbabilities p(labels.size(), 8);
  for (std::size_t f = 0; f < labels.size(); ++f) {
    for (int c = 0; c < 8; ++c) p(f, c) = 0.001f;
    p(f, labels[f] - 1) = static_cast<float>(sure);
    if (rival[f] != labels[f]) p(f, rival[f] - 1) = static_cast<float>(1.0 - sure - 0.006);
  }
  return p;
}

}  // namespace

TEST_CASE("part graph: the body's anatomy, symmetric", "[eval][part_graph]") {
  const PartGraph graph = PartGraph::body();
  CHECK(graph.classes() == 8);
  CHECK(graph.may_touch(kHead, kTorso));
  CHECK(graph.may_touch(kTorso, kHead));
  CHECK(graph.may_touch(kHand, kHand));
  CHECK(graph.may_touch(2, 3));  // hand - lower arm
  CHECK(graph.may_touch(7, 8));  // lower leg - foot
  CHECK_FALSE(graph.may_touch(kHand, kFoot));
  CHECK_FALSE(graph.may_touch(kHead, 4));   // head - upper arm
  CHECK_FALSE(graph.may_touch(kTorso, 3));  // torso - lower arm
  CHECK_THROWS_AS(PartGraph(8).connect(0, 9), Error);
}

TEST_CASE("part graph: islands and the share that touches no allowed part", "[eval][part_graph]") {
  const TriangleMesh mesh = make_plane_grid(12, 12, 1.0, 1.0);
  const FaceData<int> labels = head_torso_foot_labels(mesh);
  const std::vector<LabelIsland> islands = label_islands(mesh, labels, PartGraph::body());
  REQUIRE(islands.size() == 3);
  double foot_area = 0.0;
  for (const LabelIsland& island : islands) {
    CHECK(island.impossible == (island.label == kFoot));  // head and torso touch each other
    if (island.label == kFoot) foot_area = island.area;
  }
  CHECK(foot_area == Approx(0.0625));  // 3 x 3 cells of 1/144
  CHECK(impossible_island_share(mesh, labels, PartGraph::body()) == Approx(0.0625));

  // A single label (no neighbours) and unlabelled faces make no impossible island.
  FaceData<int> torso(static_cast<std::size_t>(mesh.num_faces()), kTorso);
  CHECK(impossible_island_share(mesh, torso, PartGraph::body()) == 0.0);
  FaceData<int> foot_in_nothing = labels;
  for (std::size_t f = 0; f < labels.size(); ++f)
    if (labels[f] != kFoot) foot_in_nothing[f] = 0;
  CHECK(impossible_island_share(mesh, foot_in_nothing, PartGraph::body()) == 0.0);

  FaceData<int> short_labels(3, kTorso);
  CHECK_THROWS_AS(label_islands(mesh, short_labels, PartGraph::body()), Error);
}

TEST_CASE("part graph: boundary costs counted over meshes, a semimetric, JSON round trip", "[eval][part_graph]") {
  const TriangleMesh mesh = make_plane_grid(12, 12, 1.0, 1.0);
  const FaceData<int> labels = head_torso_foot_labels(mesh);
  FaceData<int> head_torso = labels;
  for (int& l : head_torso.values())
    if (l == kFoot) l = kTorso;
  PartBoundaryCosts costs(8);
  costs.add(mesh, labels);
  costs.add(mesh, head_torso);
  CHECK(costs.meshes() == 2);
  CHECK(costs(kTorso, kTorso) == 0.0);
  CHECK(costs(kHead, kTorso) == Approx(1.0));                        // in both meshes
  CHECK(costs(kTorso, kFoot) == Approx(1.0 + std::log(3.0 / 2.0)));  // in one of two
  CHECK(costs(kHand, kFoot) == Approx(1.0 + std::log(3.0)));         // in none
  CHECK(costs(kFoot, kTorso) == costs(kTorso, kFoot));

  const PartBoundaryCosts read = PartBoundaryCosts::from_json(costs.to_json());
  for (int a = 1; a <= 8; ++a)
    for (int b = 1; b <= 8; ++b) CHECK(read(a, b) == costs(a, b));
  nlohmann::json broken = costs.to_json();
  broken["meshes_with_boundary"][1] = 7;  // not symmetric, above the mesh count
  CHECK_THROWS_AS(PartBoundaryCosts::from_json(broken), Error);
  CHECK_THROWS_AS(PartBoundaryCosts::from_json(nlohmann::json{{"classes", 8}}), Error);
  FaceData<int> out_of_range(static_cast<std::size_t>(mesh.num_faces()), 9);
  CHECK_THROWS_AS(costs.add(mesh, out_of_range), Error);
}

TEST_CASE("part graph labelling: an unsure island that no part may touch is absorbed, a sure one stays",
          "[eval][part_graph]") {
  const TriangleMesh mesh = make_plane_grid(12, 12, 1.0, 1.0);
  const FaceData<int> labels = head_torso_foot_labels(mesh);
  FaceData<int> without_foot = labels;
  for (int& l : without_foot.values())
    if (l == kFoot) l = kTorso;
  PartBoundaryCosts costs(8);
  for (int k = 0; k < 9; ++k) costs.add(mesh, without_foot);  // torso and foot never meet: cost 1 + log 10

  // The network leans to foot in the square (0.6 against 0.394 torso), sure elsewhere.
  const FaceProbabilities unsure = favouring(labels, without_foot, 0.6);
  PartGraphLabellingOptions off;
  off.boundary_weight = 0.0;
  CHECK(label_faces_on_part_graph(mesh, unsure, costs, off) == labels);  // the most probable labels
  PartGraphLabellingOptions on;
  on.boundary_weight = 1.0;
  CHECK(label_faces_on_part_graph(mesh, unsure, costs, on) == without_foot);

  // Sure of the foot (0.99): its 3 x 3 cells outweigh their border at the same weight.
  const FaceProbabilities sure = favouring(labels, without_foot, 0.99);
  CHECK(label_faces_on_part_graph(mesh, sure, costs, on) == labels);

  // The head - torso boundary, allowed and sure, stays where it is at any weight.
  on.boundary_weight = 20.0;
  const FaceData<int> strong = label_faces_on_part_graph(mesh, favouring(without_foot, without_foot, 0.95), costs, on);
  CHECK(strong == without_foot);

  FaceProbabilities wrong_rows(3, 8);
  CHECK_THROWS_AS(label_faces_on_part_graph(mesh, wrong_rows, costs, on), Error);
}
