#include "host/dataset/dataset_index.hpp"

#include <catch2/catch.hpp>

#include "host/core/error.hpp"
#include "tests/host/dataset/dataset_fixtures.hpp"

using patchseg::DatasetLayout;
using patchseg::LabelKind;
using patchseg::Split;
using patchseg::test::find_entry;
using patchseg::test::fixture_dataset;
using patchseg::test::has_problem;

TEST_CASE("layouts are detected from their folders", "[dataset][index]") {
  CHECK(patchseg::detect_dataset_layout(fixture_dataset("meshcnn")) == DatasetLayout::kMeshCnn);
  CHECK(patchseg::detect_dataset_layout(fixture_dataset("maron")) == DatasetLayout::kMaron);
  CHECK(patchseg::detect_dataset_layout(fixture_dataset("generic")) == DatasetLayout::kGeneric);
  CHECK(patchseg::detect_dataset_layout(fixture_dataset("generic_malformed")) == DatasetLayout::kGeneric);
  CHECK_THROWS_AS(patchseg::detect_dataset_layout(fixture_dataset("does_not_exist")), patchseg::InputError);
  // An override that does not fit the folders is an error, not a silent empty index.
  patchseg::DatasetIndexOptions options;
  options.layout = DatasetLayout::kMaron;
  CHECK_THROWS_AS(patchseg::index_dataset(fixture_dataset("meshcnn"), options), patchseg::InputError);
  CHECK(patchseg::parse_dataset_layout("meshcnn") == DatasetLayout::kMeshCnn);
  CHECK_THROWS_AS(patchseg::parse_dataset_layout("shapenet"), patchseg::Error);
}

TEST_CASE("MeshCNN layout: splits, subsets from the file names, edge labels", "[dataset][index]") {
  const auto index = patchseg::index_dataset(fixture_dataset("meshcnn"));
  CHECK(index.layout == DatasetLayout::kMeshCnn);
  CHECK(index.problems.empty());
  REQUIRE(index.entries.size() == 4);
  // Sorted by split, subset, name.
  CHECK(index.entries[0].name == "faust__tr_reg_900");
  CHECK(index.entries[0].subset == "faust");
  CHECK(index.entries[1].name == "MIT_animation__meshes_march1__meshes__mesh_9000");
  CHECK(index.entries[1].subset == "mit");
  CHECK(index.entries[2].name == "tetra");
  CHECK(index.entries[2].subset == "train");  // no "<subset>__" prefix
  CHECK(index.entries[3].name == "shrec__16");
  CHECK(index.entries[3].split == Split::kTest);
  CHECK(index.entries[3].subset == "shrec");
  for (const auto& entry : index.entries) {
    CHECK(entry.labels.kind == LabelKind::kEdge);
    CHECK(entry.labels.path.size() > 5);
    CHECK(entry.labels.path.substr(entry.labels.path.size() - 5) == ".eseg");
    CHECK_FALSE(entry.labels.soft_path.empty());
  }
}

TEST_CASE("MeshCNN layout: missing and orphan label files are named", "[dataset][index]") {
  const auto index = patchseg::index_dataset(fixture_dataset("meshcnn_malformed"));
  CHECK(index.entries.size() == 2);  // faust__a (no soft labels) and d
  CHECK(has_problem(index.problems, "sseg/faust__a.seseg", "missing soft edge label file"));
  CHECK(has_problem(index.problems, "seg/b.eseg", "missing edge label file"));
  CHECK(has_problem(index.problems, "seg/c.eseg", "without a mesh"));
  CHECK(has_problem(index.problems, "sseg/c.seseg", "without a mesh"));
  CHECK(index.problems.size() == 4);
}

TEST_CASE("Maron layout: subsets, shared label files, shrec numbering", "[dataset][index]") {
  const auto index = patchseg::index_dataset(fixture_dataset("maron"));
  CHECK(index.layout == DatasetLayout::kMaron);
  CHECK(index.problems.empty());
  CHECK(index.entries.size() == 8);
  const auto* adobe = find_entry(index, "adobe__ToonA");
  REQUIRE(adobe != nullptr);
  CHECK(adobe->subset == "adobe");
  CHECK_FALSE(adobe->labels.shared);
  const auto* faust = find_entry(index, "faust__tr_reg_901");
  REQUIRE(faust != nullptr);
  CHECK(faust->labels.shared);
  CHECK(faust->labels.path == fixture_dataset("maron") + "/segs/train/faust/faust_corrected.txt");
  const auto* squat = find_entry(index, "MIT_animation__meshes_squat1__meshes__mesh_9000");
  REQUIRE(squat != nullptr);
  CHECK(squat->subset == "mit");
  CHECK(squat->labels.path == fixture_dataset("maron") + "/segs/train/mit/mit_squat1_corrected.txt");
  const auto* scape = find_entry(index, "scape__mesh900");
  REQUIRE(scape != nullptr);
  CHECK(scape->labels.path == fixture_dataset("maron") + "/segs/train/scape/scape_corrected.txt");
  const auto* twelve = find_entry(index, "shrec__12_fix_orientation");
  REQUIRE(twelve != nullptr);
  CHECK(twelve->split == Split::kTest);
  CHECK(twelve->subset == "shrec");
  CHECK(twelve->labels.path == fixture_dataset("maron") + "/segs/test/shrec/shrec_12_full.txt");
  for (const auto& entry : index.entries) CHECK(entry.labels.kind == LabelKind::kFace);
}

TEST_CASE("Maron layout: a missing shared file is named once", "[dataset][index]") {
  const auto index = patchseg::index_dataset(fixture_dataset("maron_malformed"));
  CHECK(has_problem(index.problems, "segs/train/faust/faust_corrected.txt", "missing face label file"));
  CHECK(has_problem(index.problems, "segs/test/shrec/shrec_18_full.txt", "missing face label file"));
  CHECK(has_problem(index.problems, "segs/test/shrec/shrec_4_full.txt", "without a mesh"));
  CHECK(index.problems.size() == 3);
  CHECK(index.entries.size() == 2);  // the two scape meshes
}

TEST_CASE("generic layout: split and subset folders, sibling or separate label files", "[dataset][index]") {
  const auto index = patchseg::index_dataset(fixture_dataset("generic"));
  CHECK(index.layout == DatasetLayout::kGeneric);
  CHECK(index.problems.empty());
  REQUIRE(index.entries.size() == 3);
  const auto* oct = find_entry(index, "oct");
  REQUIRE(oct != nullptr);
  CHECK(oct->split == Split::kTrain);
  CHECK(oct->subset == "train");
  CHECK(oct->labels.kind == LabelKind::kAuto);
  CHECK(oct->labels.path == fixture_dataset("generic") + "/labels/train/oct.txt");
  const auto* oct2 = find_entry(index, "oct2");
  REQUIRE(oct2 != nullptr);
  CHECK(oct2->split == Split::kTest);
  CHECK(oct2->labels.path == fixture_dataset("generic") + "/meshes/test/oct2.txt");
  const auto* pyr = find_entry(index, "bodies__pyr");
  REQUIRE(pyr != nullptr);
  CHECK(pyr->subset == "bodies");
  CHECK(pyr->labels.kind == LabelKind::kFace);  // from the .face.txt name

  patchseg::DatasetIndexOptions forced;
  forced.generic_label_kind = LabelKind::kVertex;
  const auto vertex_index = patchseg::index_dataset(fixture_dataset("generic"), forced);
  CHECK(find_entry(vertex_index, "oct")->labels.kind == LabelKind::kVertex);
  CHECK(find_entry(vertex_index, "bodies__pyr")->labels.kind == LabelKind::kFace);
}
