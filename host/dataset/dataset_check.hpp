#pragma once
// Reads every entry of a dataset index and names each file that is missing,
// malformed or inconsistent with its mesh.

#include <functional>
#include <vector>

#include "host/dataset/dataset_index.hpp"
#include "host/dataset/labeled_mesh.hpp"

namespace patchseg {

struct DatasetCheck {
  // The index's own problems, then one per entry that failed to load (the file
  // at fault and why: label count not equal to the element count, a label
  // outside 1..8, a line that is not an integer, a mesh that cannot be read).
  // A problem of a shared label file is listed once.
  std::vector<DatasetProblem> problems;
  int entries_read = 0;    // entries loaded without error
  int entries_failed = 0;  // entries that raised a problem
};

// Loads every entry in index order with `options`; `on_mesh`, when set, is
// called with each entry that loads (so a caller can measure something over
// the dataset without reading it twice).
DatasetCheck check_dataset(const DatasetIndex& index, const LabelTransferOptions& options = {},
                           const std::function<void(const LabeledMesh&)>& on_mesh = {});

// Loads each entry once and rethrows the first one's error (an InputError
// naming the file), so that a command writing one output per mesh refuses a
// broken dataset before it writes anything.
void require_loadable(const std::vector<DatasetEntry>& entries, const LabelTransferOptions& options = {});

}  // namespace patchseg
