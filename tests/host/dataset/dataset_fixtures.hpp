#pragma once
// Paths and look-ups for the committed fixture datasets in tests/data/datasets
// (tetrahedra, octahedra and a square pyramid in every layout).

#include <algorithm>
#include <string>

#include "host/dataset/dataset_index.hpp"

namespace patchseg::test {

inline std::string fixture_dataset(const std::string& name) {
  return std::string(PATCHSEG_TEST_DATA) + "/datasets/" + name;
}

inline const DatasetEntry* find_entry(const DatasetIndex& index, const std::string& name) {
  const auto it =
      std::find_if(index.entries.begin(), index.entries.end(), [&](const DatasetEntry& e) { return e.name == name; });
  return it == index.entries.end() ? nullptr : &*it;
}

// True when some problem's path ends with `path_suffix` and its text contains `text`.
inline bool has_problem(const std::vector<DatasetProblem>& problems, const std::string& path_suffix,
                        const std::string& text) {
  return std::any_of(problems.begin(), problems.end(), [&](const DatasetProblem& p) {
    return p.path.size() >= path_suffix.size() &&
           p.path.compare(p.path.size() - path_suffix.size(), path_suffix.size(), path_suffix) == 0 &&
           p.problem.find(text) != std::string::npos;
  });
}

}  // namespace patchseg::test
