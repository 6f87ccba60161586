#pragma once
// Label files: plain text, one entry per element and per line.
//
//   hard labels  one integer per line, 1..8 (body_part_label.hpp); used for
//                per-face (.txt of Maron et al.), per-vertex and per-edge (.eseg)
//                labels alike; the element kind is the caller's business.
//   soft labels  eight non-negative numbers per line separated by blanks, the
//                score of each class for the element (MeshCNN's .seseg).
//
// Leading and trailing blanks and a final newline are ignored; blank lines are
// accepted only at the end of the file. Every other departure throws an
// InputError naming the file and the 1-based line.

#include <array>
#include <string>
#include <vector>

#include "host/dataset/body_part_label.hpp"

namespace patchseg {

using SoftLabel = std::array<double, kNumBodyParts>;  // score of labels 1..8, index label - 1

// One integer 1..8 per line (0 too, kUnlabelled, when allow_unlabelled). Throws
// InputError on a missing file, a line that is not an integer, or a label
// outside that range.
std::vector<int> read_label_file(const std::string& path, bool allow_unlabelled = false);

// Eight numbers per line. Throws InputError on a missing file, a line without
// exactly eight finite numbers, or a negative score.
std::vector<SoftLabel> read_soft_label_file(const std::string& path);

// Writes one integer per line (labels are not range-checked, so predictions of
// any model can be written).
void write_label_file(const std::string& path, const std::vector<int>& labels);

}  // namespace patchseg
