#pragma once
// Text in the pictures (plot titles, axis labels, tick values, legends),
// drawn with FreeType from DejaVu Sans (Debian's fonts-dejavu-core), which is
// looked for at run time in kFontPaths. Without it the pictures are drawn
// without their text: text_available() says so, for the caller to report.

#include <array>
#include <string>

#include "host/render/rgb_image.hpp"

namespace patchseg {

// Where the font is looked for, in order.
inline constexpr std::array<const char*, 2> kFontPaths = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                                                          "/usr/local/share/fonts/DejaVuSans.ttf"};

// The font file in use, or "" when none of kFontPaths can be loaded.
const std::string& font_path();
inline bool text_available() { return !font_path().empty(); }
// What to install when text_available() is false.
inline constexpr const char* kMissingFontAdvice =
    "no font found (looked for DejaVu Sans; on Debian: apt-get install fonts-dejavu-core), so the picture has no text";

// Where (x, y) is on the text's box.
enum class TextAnchor { kLeft, kCenter, kRight };

struct TextStyle {
  int pixel_height = 13;  // the font's em height in pixels
  Rgb color{0, 0, 0};
  TextAnchor anchor = TextAnchor::kLeft;
  bool vertical = false;  // turned a quarter anticlockwise, reading bottom to top
};

// Width of `text` in pixels along its baseline (0 without a font).
int text_width(const std::string& text, int pixel_height);

// Draws `text` (UTF-8) with its box anchored at x and its vertical middle at
// y (for vertical text: its middle at x and the anchor along y, kLeft at the
// bottom), blended over the image's pixels and clipped to it.
void draw_text(RgbImage& image, const std::string& text, int x, int y, const TextStyle& style = {});

}  // namespace patchseg
