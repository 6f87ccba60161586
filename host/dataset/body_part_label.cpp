#include "host/dataset/body_part_label.hpp"

#include <array>

#include "host/core/error.hpp"

namespace patchseg {

std::string body_part_name(int label) {
  static const std::array<const char*, kNumBodyParts> kNames = {"head",  "hand",      "lower arm", "upper arm",
                                                                "torso", "upper leg", "lower leg", "foot"};
  if (!is_body_part_label(label)) throw Error("body part label " + std::to_string(label) + " outside 1..8");
  return kNames[body_part_slot(label)];
}

std::array<std::uint8_t, 3> body_part_color(int label) {
  // Neighbouring parts (hand / lower arm / upper arm, upper / lower leg /
  // foot) get contrasting hues.
  static const std::array<std::array<std::uint8_t, 3>, kNumBodyParts> kColors = {{
      {230, 159, 0},    // head: orange
      {204, 121, 167},  // hand: pink
      {0, 114, 178},    // lower arm: blue
      {86, 180, 233},   // upper arm: sky blue
      {0, 158, 115},    // torso: green
      {213, 94, 0},     // upper leg: vermilion
      {240, 228, 66},   // lower leg: yellow
      {120, 72, 160},   // foot: purple
  }};
  if (!is_body_part_label(label)) return {160, 160, 160};
  return kColors[body_part_slot(label)];
}

}  // namespace patchseg
