#include "host/dataset/dataset_check.hpp"

#include <catch2/catch.hpp>

#include "tests/host/dataset/dataset_fixtures.hpp"

using patchseg::test::fixture_dataset;
using patchseg::test::has_problem;

TEST_CASE("clean fixtures check without problems", "[dataset][check]") {
  for (const char* name : {"meshcnn", "maron", "generic"}) {
    INFO(name);
    const auto index = patchseg::index_dataset(fixture_dataset(name));
    int visited = 0;
    const auto check = patchseg::check_dataset(index, {}, [&](const patchseg::LabeledMesh&) { ++visited; });
    CHECK(check.problems.empty());
    CHECK(check.entries_failed == 0);
    CHECK(check.entries_read == static_cast<int>(index.entries.size()));
    CHECK(visited == check.entries_read);
  }
}

TEST_CASE("every malformed file is named with its defect", "[dataset][check]") {
  SECTION("generic") {
    const auto check = patchseg::check_dataset(patchseg::index_dataset(fixture_dataset("generic_malformed")));
    CHECK(has_problem(check.problems, "missing_labels.off", "no label file"));
    CHECK(has_problem(check.problems, "wrong_count.txt", "5 labels, but"));
    CHECK(has_problem(check.problems, "wrong_count.txt", "has 6 vertices and 8 faces"));
    CHECK(has_problem(check.problems, "label_zero.txt", "line 3: label 0 outside 1..8"));
    CHECK(has_problem(check.problems, "label_nine.txt", "line 8: label 9 outside 1..8"));
    CHECK(has_problem(check.problems, "not_integer.txt", "line 3: 'head' is not an integer"));
    CHECK(has_problem(check.problems, "labels/orphan.txt", "without a mesh"));
    CHECK(check.problems.size() == 6);
    CHECK(check.entries_read == 1);  // good.off
    CHECK(check.entries_failed == 4);
  }
  SECTION("MeshCNN") {
    const auto check = patchseg::check_dataset(patchseg::index_dataset(fixture_dataset("meshcnn_malformed")));
    CHECK(has_problem(check.problems, "seg/d.eseg", "5 edge labels, but"));
    CHECK(has_problem(check.problems, "seg/d.eseg", "has 6 edges"));
    CHECK(check.problems.size() == 5);
  }
  SECTION("Maron: a wrong shared file is named once") {
    const auto check = patchseg::check_dataset(patchseg::index_dataset(fixture_dataset("maron_malformed")));
    CHECK(has_problem(check.problems, "segs/train/scape/scape_corrected.txt", "7 face labels, but"));
    CHECK(check.problems.size() == 4);
    CHECK(check.entries_failed == 2);
  }
}
