#include "host/descriptors/shape_descriptors.hpp"

#include <catch2/catch.hpp>
#include <filesystem>

#include "host/core/error.hpp"
#include "host/mesh/loop_subdivision.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "tests/host/descriptors/descriptor_test_support.hpp"

using namespace patchseg;
using namespace patchseg::test;

namespace {

// Small but complete options: fewer eigenpairs and AGD sources keep the tests fast.
ShapeDescriptorOptions test_options(const std::string& set) {
  ShapeDescriptorOptions o;
  o.feature_set = set;
  o.spectrum.num_eigenpairs = 40;
  o.agd.num_sources = 24;
  return o;
}

// Largest difference per channel, with the channel's name on failure.
void check_same(const ShapeDescriptors& a, const ShapeDescriptors& b) {
  REQUIRE(a.values.rows() == b.values.rows());
  REQUIRE(a.channel_names == b.channel_names);
  for (int c = 0; c < a.num_channels(); ++c) {
    INFO(a.channel_names[c]);
    CHECK((a.values.col(c) - b.values.col(c)).cwiseAbs().maxCoeff() < kNormalizedInvariance);
  }
}

}  // namespace

TEST_CASE("feature sets parse the paper's letters", "[descriptors][shape]") {
  const FeatureSet wca = FeatureSet::parse("WCA");
  CHECK((wca.wks && wca.curvature && wca.agd && !wca.sihks));
  CHECK(FeatureSet::parse("acws").letters() == "SWCA");
  CHECK(FeatureSet::parse("SWA").letters() == "SWA");
  CHECK(FeatureSet{}.letters() == "WCA");
  CHECK_THROWS_WITH(FeatureSet::parse("WX"), Catch::Contains("unknown letter 'X'"));
  CHECK_THROWS_WITH(FeatureSet::parse("WCW"), Catch::Contains("repeated"));
  CHECK_THROWS_AS(FeatureSet::parse(""), Error);
}

TEST_CASE("channel names and counts match the paper's feature sets", "[descriptors][shape]") {
  CHECK(descriptor_channel_names(FeatureSet::parse("WCA")).size() == 31);
  CHECK(descriptor_channel_names(FeatureSet::parse("SWA")).size() == 46);
  const std::vector<std::string> all = descriptor_channel_names(FeatureSet::parse("SWCA"));
  REQUIRE(all.size() == 50);
  CHECK(all[0] == "wks_00");
  CHECK(all[25] == "wks_25");
  CHECK(all[26] == "curv_min");
  CHECK(all[27] == "curv_max");
  CHECK(all[28] == "curv_mean");
  CHECK(all[29] == "curv_gauss");
  CHECK(all[30] == "agd");
  CHECK(all[31] == "sihks_00");
  CHECK(all[49] == "sihks_18");
}

TEST_CASE("every kind is normalized to exactly [0, 1] over its block", "[descriptors][shape]") {
  const TriangleMesh mesh = make_bent_ellipsoid(3);
  const ShapeDescriptors d = compute_shape_descriptors(mesh, test_options("SWCA"));
  REQUIRE(d.values.rows() == mesh.num_vertices());
  REQUIRE(d.num_channels() == 50);
  REQUIRE(d.values.allFinite());
  CHECK(d.values.minCoeff() == 0.0f);
  CHECK(d.values.maxCoeff() == 1.0f);
  // The WKS and SI-HKS blocks reach 0 and 1 somewhere in the block, each
  // curvature channel and AGD in its own column.
  CHECK(d.values.leftCols(26).minCoeff() == 0.0f);
  CHECK(d.values.leftCols(26).maxCoeff() == 1.0f);
  CHECK(d.values.rightCols(19).minCoeff() == 0.0f);
  CHECK(d.values.rightCols(19).maxCoeff() == 1.0f);
  for (const char* name : {"curv_min", "curv_max", "curv_mean", "curv_gauss", "agd"}) {
    INFO(name);
    CHECK(d.values.col(d.channel_index(name)).minCoeff() == 0.0f);
    CHECK(d.values.col(d.channel_index(name)).maxCoeff() == 1.0f);
  }
  CHECK_THROWS_WITH(d.channel_index("wks_26"), Catch::Contains("curv_gauss"));
  // WCA is the first 31 columns of SWCA.
  const ShapeDescriptors wca = compute_shape_descriptors(mesh, test_options("WCA"));
  CHECK((wca.values - d.values.leftCols(31)).cwiseAbs().maxCoeff() < kNormalizedInvariance);
}

TEST_CASE("descriptors are invariant to rigid motion, reindexing and uniform scaling", "[descriptors][shape]") {
  const TriangleMesh mesh = make_bent_ellipsoid(3);
  const ShapeDescriptorOptions options = test_options("SWCA");
  const ShapeDescriptors base = compute_shape_descriptors(mesh, options);

  SECTION("rigid motion") {
    const ShapeDescriptors moved =
        compute_shape_descriptors(transformed(mesh, some_rotation(), Eigen::Vector3d(3.0, -1.0, 0.5)), options);
    check_same(base, moved);
  }
  SECTION("uniform scaling (every channel, after normalization)") {
    check_same(base, compute_shape_descriptors(
                         transformed(mesh, 3.7 * Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()), options));
  }
  SECTION("vertex and face reindexing") {
    const Reindexed r = reindexed(mesh, 11);
    ShapeDescriptors d = compute_shape_descriptors(r.mesh, options);
    ShapeDescriptors back = d;
    for (int i = 0; i < mesh.num_vertices(); ++i) back.values.row(r.old_of_new[i]) = d.values.row(i);
    check_same(base, back);
  }
}

TEST_CASE("open meshes, several components and degenerate faces give finite channels", "[descriptors][shape]") {
  TriangleMesh mesh =
      merge_meshes(make_bent_ellipsoid(2),
                   transformed(make_cylinder(0.5, 2.0, 24, 8), Eigen::Matrix3d::Identity(), Eigen::Vector3d(4, 0, 0)));
  // A sliver and an isolated vertex.
  const int nv = mesh.num_vertices();
  mesh.vertices.conservativeResize(nv + 2, 3);
  mesh.vertices.row(nv) = 0.5 * (mesh.vertices.row(mesh.faces(0, 0)) + mesh.vertices.row(mesh.faces(0, 1)));
  mesh.vertices.row(nv + 1) = Eigen::RowVector3d(-7, 0, 0);
  mesh.faces.conservativeResize(mesh.num_faces() + 1, 3);
  mesh.faces.row(mesh.num_faces() - 1) = Eigen::RowVector3i(mesh.faces(0, 1), mesh.faces(0, 0), nv);
  const ShapeDescriptors d = compute_shape_descriptors(mesh, test_options("SWCA"));
  REQUIRE(d.values.allFinite());
  CHECK(d.valid[nv] == 0);
  CHECK(d.valid[nv + 1] == 0);
  CHECK(d.values.row(nv).cwiseAbs().maxCoeff() == 0.0f);
  CHECK(d.values.row(nv + 1).cwiseAbs().maxCoeff() == 0.0f);
  CHECK(d.values.minCoeff() >= 0.0f);
  CHECK(d.values.maxCoeff() <= 1.0f);
}

TEST_CASE("descriptors of a shared human mesh", "[descriptors][shape][shared]") {
  const std::filesystem::path dir = std::filesystem::path(PATCHSEG_SHARED_DATA) / "human_seg" / "train";
  if (!std::filesystem::is_directory(dir)) {
    WARN("shared data not found at " << dir.string() << "; skipping");
    return;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".obj") files.push_back(entry.path());
  REQUIRE_FALSE(files.empty());
  std::sort(files.begin(), files.end());
  const ValidatedMesh mesh = load_mesh(files.front().string());
  const ShapeDescriptors d = compute_shape_descriptors(mesh.working, test_options("SWCA"));
  CHECK(d.values.rows() == mesh.working.num_vertices());
  CHECK(d.values.allFinite());
  CHECK(d.values.minCoeff() == 0.0f);
  CHECK(d.values.maxCoeff() == 1.0f);
}
