#include "host/dataset/body_part_label.hpp"

#include <array>

#include "host/core/error.hpp"

namespace patchseg {

std::string body_part_name(int label) {
  static const std::array<const char*, kNumBodyParts> kNames = {
      "head", "hand", "lower arm", "upper arm", "torso", "upper leg", "lower leg", "foot"};
  if (!is_body_part_label(label))
    throw Error("body part label " + std::to_string(label) + " outside 1..8");
  return kNames[static_cast<std::size_t>(label - kFirstBodyPart)];
}

}  // namespace patchseg
