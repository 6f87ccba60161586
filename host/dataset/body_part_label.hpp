#pragma once
// The eight body-part labels of the human segmentation benchmark. Labels are
// stored as written in the label files, 1..8, everywhere in the host library.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace patchseg {

inline constexpr int kNumBodyParts = 8;
inline constexpr int kFirstBodyPart = 1;  // labels are kFirstBodyPart .. kNumBodyParts
// A ground-truth face of no body part (the debris of a scan): scored nowhere.
// Accepted in face label files only where a caller asks for it
// (LabelTransferOptions::allow_unlabelled), so a 0 in a training set stays an error.
inline constexpr int kUnlabelled = 0;

// 1 head, 2 hand, 3 lower arm, 4 upper arm, 5 torso, 6 upper leg, 7 lower leg, 8 foot.
// Throws patchseg::Error for a label outside 1..8.
std::string body_part_name(int label);

// A distinct colour per body part (label 1..8), for meshes and pictures;
// grey for anything else (unlabelled).
std::array<std::uint8_t, 3> body_part_color(int label);

inline bool is_body_part_label(int label) { return label >= kFirstBodyPart && label < kFirstBodyPart + kNumBodyParts; }

// The 0-based index of a body-part label, for per-part arrays.
inline std::size_t body_part_slot(int label) { return static_cast<std::size_t>(label - kFirstBodyPart); }

}  // namespace patchseg
