#include "host/mesh/mesh_perturbation.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "host/core/error.hpp"
#include "host/mesh/mesh_primitives.hpp"

using namespace patchseg;

namespace {

// 2562 vertices on the unit sphere: the outward normal at p is p itself.
const TriangleMesh& sphere() {
  static const TriangleMesh mesh = make_icosphere(1.0, 4);
  return mesh;
}

double root_mean_square(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / static_cast<double>(values.size()));
}

std::set<int> removed_faces(const MeshPerturbation& p, int num_faces) {
  std::set<int> removed;
  for (int f = 0; f < num_faces; ++f) removed.insert(f);
  for (int source : p.source_face) removed.erase(source);
  return removed;
}

}  // namespace

TEST_CASE("Normal noise moves each vertex along its normal by the requested sigma", "[mesh][perturb]") {
  MeshPerturbationOptions options;
  options.noise = 0.005;
  const MeshPerturbation p = perturb_mesh(sphere(), options, 7);
  const double diagonal = bounding_box_diagonal(sphere());
  CHECK(diagonal == Approx(2.0 * std::sqrt(3.0)).epsilon(1e-3));
  REQUIRE(p.mesh.num_vertices() == sphere().num_vertices());
  CHECK(p.mesh.faces == sphere().faces);
  std::vector<double> along, across;
  for (int v = 0; v < sphere().num_vertices(); ++v) {
    const Eigen::Vector3d n = sphere().vertex(v).normalized();
    const Eigen::Vector3d d = p.mesh.vertex(v) - sphere().vertex(v);
    along.push_back(d.dot(n));
    across.push_back((d - d.dot(n) * n).norm());
  }
  // 2562 draws: the sample sigma is within 5% (3.5 of its standard errors).
  CHECK(root_mean_square(along) == Approx(0.005 * diagonal).epsilon(0.05));
  // The area-weighted normal of an icosphere is within a few degrees of the radius.
  CHECK(root_mean_square(across) < 0.1 * 0.005 * diagonal);
}

TEST_CASE("Isotropic noise has the requested sigma along every axis", "[mesh][perturb]") {
  MeshPerturbationOptions options;
  options.noise = 0.002;
  options.noise_direction = NoiseDirection::kIsotropic;
  const MeshPerturbation p = perturb_mesh(sphere(), options, 3);
  const double sigma = 0.002 * bounding_box_diagonal(sphere());
  for (int axis = 0; axis < 3; ++axis) {
    INFO("axis " << axis);
    std::vector<double> d;
    double mean = 0.0;
    for (int v = 0; v < sphere().num_vertices(); ++v) {
      d.push_back(p.mesh.vertices(v, axis) - sphere().vertices(v, axis));
      mean += d.back();
    }
    CHECK(root_mean_square(d) == Approx(sigma).epsilon(0.05));
    CHECK(std::abs(mean / static_cast<double>(d.size())) < 0.1 * sigma);
  }
  CHECK(parse_noise_direction("isotropic") == NoiseDirection::kIsotropic);
  CHECK(to_string(parse_noise_direction("normal")) == "normal");
  CHECK_THROWS_AS(parse_noise_direction("tangent"), Error);
}

TEST_CASE("Holes remove the requested share of faces and keep every vertex", "[mesh][perturb]") {
  const int nf = sphere().num_faces();
  MeshPerturbationOptions options;
  options.hole_fraction = 0.2;
  const MeshPerturbation p20 = perturb_mesh(sphere(), options, 11);
  options.hole_fraction = 0.05;
  const MeshPerturbation p5 = perturb_mesh(sphere(), options, 11);
  CHECK(p20.mesh.num_faces() == nf - static_cast<int>(std::lround(0.2 * nf)));
  CHECK(p5.mesh.num_faces() == nf - static_cast<int>(std::lround(0.05 * nf)));
  for (const MeshPerturbation* p : {&p5, &p20}) {
    CHECK(p->mesh.vertices == sphere().vertices);
    REQUIRE(p->source_face.size() == static_cast<std::size_t>(p->mesh.num_faces()));
    // The kept faces, in their order, each the input face it names.
    for (int f = 0; f < p->mesh.num_faces(); ++f) {
      CHECK(p->mesh.faces.row(f) == sphere().faces.row(p->source_face[f]));
      if (f > 0) CHECK(p->source_face[f] > p->source_face[f - 1]);
    }
  }
  // One stream of draws: the faces removed at 5% are among those removed at 20%.
  const std::set<int> r5 = removed_faces(p5, nf), r20 = removed_faces(p20, nf);
  for (int f : r5) CHECK(r20.count(f) == 1);
  // Spread over the whole sphere, not one cap: both hemispheres lose about half.
  int upper = 0;
  for (int f : r20) upper += sphere().vertex(sphere().faces(f, 0)).z() > 0.0 ? 1 : 0;
  CHECK(upper > 0.4 * static_cast<double>(r20.size()));
  CHECK(upper < 0.6 * static_cast<double>(r20.size()));
}

TEST_CASE("Debris faces and stray vertices are added inside the bounding box", "[mesh][perturb]") {
  const TriangleMesh& mesh = sphere();
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  MeshPerturbationOptions options;
  options.debris_faces = 25;
  options.debris_size = 0.02;
  options.stray_vertices = 9;
  const MeshPerturbation p = perturb_mesh(mesh, options, 5);
  REQUIRE(p.mesh.num_vertices() == nv + 3 * 25 + 9);
  REQUIRE(p.mesh.num_faces() == nf + 25);
  CHECK(p.mesh.vertices.topRows(nv) == mesh.vertices);
  CHECK(p.mesh.faces.topRows(nf) == mesh.faces);
  const double side = 0.02 * bounding_box_diagonal(mesh);
  std::set<int> used;
  for (int f = nf; f < nf + 25; ++f) {
    CHECK(p.source_face[f] == -1);
    for (int k = 0; k < 3; ++k) {
      const int v = p.mesh.faces(f, k);
      CHECK(v == nv + 3 * (f - nf) + k);  // vertices of its own: disconnected from the body
      used.insert(v);
      CHECK((p.mesh.vertex(v) - p.mesh.vertex(p.mesh.faces(f, (k + 1) % 3))).norm() == Approx(side));
      CHECK(p.mesh.vertex(v).cwiseAbs().maxCoeff() < 1.0 + side);
    }
  }
  for (int f = 0; f < nf; ++f) CHECK(p.source_face[f] == f);
  for (int v = nv + 75; v < p.mesh.num_vertices(); ++v) {
    CHECK(used.count(v) == 0);
    CHECK(p.mesh.vertex(v).cwiseAbs().maxCoeff() <= 1.0);
  }
  // The debris centres fill the box, not a corner of it.
  Eigen::Vector3d centre_sum = Eigen::Vector3d::Zero();
  for (int f = nf; f < nf + 25; ++f) centre_sum += p.mesh.vertex(p.mesh.faces(f, 0));
  CHECK((centre_sum / 25.0).norm() < 0.5);
}

TEST_CASE("Perturbations are reproducible from the seed and the name", "[mesh][perturb]") {
  MeshPerturbationOptions options;
  options.noise = 0.002;
  options.hole_fraction = 0.05;
  options.debris_faces = 3;
  options.stray_vertices = 2;
  const std::uint64_t seed = perturbation_seed("faust__tr_reg_000", 1);
  CHECK(seed == perturbation_seed("faust__tr_reg_000", 1));
  CHECK(seed != perturbation_seed("faust__tr_reg_001", 1));
  CHECK(seed != perturbation_seed("faust__tr_reg_000", 2));
  const MeshPerturbation a = perturb_mesh(sphere(), options, seed);
  const MeshPerturbation b = perturb_mesh(sphere(), options, seed);
  CHECK(a.mesh.vertices == b.mesh.vertices);
  CHECK(a.mesh.faces == b.mesh.faces);
  CHECK(a.source_face == b.source_face);
  const MeshPerturbation c = perturb_mesh(sphere(), options, perturbation_seed("faust__tr_reg_000", 2));
  CHECK(a.mesh.vertices != c.mesh.vertices);
  CHECK(a.source_face != c.source_face);
  // Each defect has its own draws: more holes leave the noise where it was.
  options.hole_fraction = 0.2;
  const MeshPerturbation d = perturb_mesh(sphere(), options, seed);
  CHECK(d.mesh.vertices.topRows(sphere().num_vertices()) == a.mesh.vertices.topRows(sphere().num_vertices()));
}

TEST_CASE("Perturbation amounts out of range are refused", "[mesh][perturb]") {
  const auto with = [](auto set) {
    MeshPerturbationOptions options;
    set(options);
    return options;
  };
  CHECK_THROWS_AS(perturb_mesh(sphere(), with([](auto& o) { o.noise = -0.1; }), 1), Error);
  CHECK_THROWS_AS(perturb_mesh(sphere(), with([](auto& o) { o.hole_fraction = 1.0; }), 1), Error);
  CHECK_THROWS_AS(perturb_mesh(sphere(), with([](auto& o) { o.debris_size = 0.0; }), 1), Error);
  CHECK_THROWS_AS(perturb_mesh(sphere(), with([](auto& o) { o.debris_faces = -1; }), 1), Error);
  CHECK_THROWS_AS(perturb_mesh(TriangleMesh{}, MeshPerturbationOptions{}, 1), Error);
  // Nothing asked, nothing changed.
  const MeshPerturbation same = perturb_mesh(sphere(), MeshPerturbationOptions{}, 1);
  CHECK(same.mesh.vertices == sphere().vertices);
  CHECK(same.mesh.faces == sphere().faces);
}
