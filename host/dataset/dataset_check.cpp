#include "host/dataset/dataset_check.hpp"

#include <set>

#include "host/core/error.hpp"

namespace patchseg {

DatasetCheck check_dataset(const DatasetIndex& index, const LabelTransferOptions& options,
                           const std::function<void(const LabeledMesh&)>& on_mesh) {
  DatasetCheck check;
  check.problems = index.problems;
  std::set<std::pair<std::string, std::string>> listed;
  std::set<std::string> shared_reported;
  for (const auto& problem : index.problems) listed.insert({problem.path, problem.problem});
  for (const auto& entry : index.entries) {
    LabeledMesh labeled;
    try {
      labeled = load_labeled_mesh(entry, options);
    } catch (const InputError& e) {
      ++check.entries_failed;
      std::string what = e.what();
      const std::string prefix = e.path() + ": ";
      if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
      const bool shared_file = entry.labels.shared && e.path() == entry.labels.path;
      if (shared_file && !shared_reported.insert(e.path()).second) continue;
      if (listed.insert({e.path(), what}).second) check.problems.push_back({e.path(), what});
      continue;
    } catch (const Error& e) {
      ++check.entries_failed;
      check.problems.push_back({entry.mesh_path, e.what()});
      continue;
    }
    ++check.entries_read;
    // Outside the try: an error of the caller's is not a problem of the dataset.
    if (on_mesh) on_mesh(labeled);
  }
  return check;
}

void require_loadable(const std::vector<DatasetEntry>& entries, const LabelTransferOptions& options) {
  for (const DatasetEntry& entry : entries) {
    try {
      load_labeled_mesh(entry, options);
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {
      throw InputError(entry.mesh_path, e.what());
    }
  }
}

}  // namespace patchseg
