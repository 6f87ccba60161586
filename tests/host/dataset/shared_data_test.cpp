// Indexes and checks the real benchmark when it is present (read in place,
// never copied); skipped otherwise.

#include <catch2/catch.hpp>
#include <filesystem>
#include <map>

#include "host/dataset/dataset_check.hpp"

TEST_CASE("the MeshCNN human_seg release indexes 381 + 18 meshes without problems", "[dataset][shared]") {
  const std::string root = std::string(PATCHSEG_SHARED_DATA) + "/human_seg";
  if (!std::filesystem::is_directory(root)) {
    WARN("skipped: " << root << " is absent");
    return;
  }
  const auto index = patchseg::index_dataset(root);
  CHECK(index.layout == patchseg::DatasetLayout::kMeshCnn);
  CHECK(index.problems.empty());
  std::map<std::pair<patchseg::Split, std::string>, int> counts;
  for (const auto& entry : index.entries) ++counts[{entry.split, entry.subset}];
  using patchseg::Split;
  CHECK(counts[{Split::kTrain, "mit"}] == 169);
  CHECK(counts[{Split::kTrain, "faust"}] == 100);
  CHECK(counts[{Split::kTrain, "scape"}] == 71);
  CHECK(counts[{Split::kTrain, "adobe"}] == 41);
  CHECK(counts[{Split::kTest, "shrec"}] == 18);
  CHECK(index.entries.size() == 399);

  const auto check = patchseg::check_dataset(index);
  for (const auto& p : check.problems) UNSCOPED_INFO(p.path << ": " << p.problem);
  CHECK(check.problems.empty());
  CHECK(check.entries_read == 399);
}
