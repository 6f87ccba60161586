#include "host/render/text.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <vector>

namespace patchseg {
namespace {

// The font, loaded on first use; FreeType faces are not thread-safe, so
// every use holds the mutex.
struct LoadedFont {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  std::string path;
  std::mutex mutex;

  LoadedFont() {
    if (FT_Init_FreeType(&library) != 0) return;
    for (const char* candidate : kFontPaths) {
      if (FT_New_Face(library, candidate, 0, &face) == 0) {
        path = candidate;
        return;
      }
    }
    face = nullptr;
  }
  ~LoadedFont() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

LoadedFont& loaded_font() {
  static LoadedFont font;
  return font;
}

// Code points of UTF-8 text; a malformed byte stands for itself.
std::vector<char32_t> code_points(const std::string& text) {
  std::vector<char32_t> points;
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const int extra = byte >= 0xF0 ? 3 : byte >= 0xE0 ? 2 : byte >= 0xC0 ? 1 : 0;
    char32_t point = extra == 0 ? byte : byte & (0x3F >> extra);
    bool whole = i + extra < text.size();
    for (int k = 1; whole && k <= extra; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      whole = (next & 0xC0) == 0x80;
      point = (point << 6) | (next & 0x3F);
    }
    if (!whole) point = byte;
    points.push_back(point);
    i += whole ? static_cast<std::size_t>(extra) + 1 : 1;
  }
  return points;
}

// Coverage of the text, 0..255 per pixel, row-major, row 0 at the top.
struct TextMask {
  int width = 0, height = 0;
  std::vector<std::uint8_t> alpha;
  std::uint8_t& at(int x, int y) { return alpha[static_cast<std::size_t>(y) * width + x]; }
};

// Caller holds the font's mutex.
TextMask render_mask(LoadedFont& font, const std::string& text, int pixel_height) {
  TextMask mask;
  if (!font.face || FT_Set_Pixel_Sizes(font.face, 0, static_cast<FT_UInt>(pixel_height)) != 0) return mask;
  const std::vector<char32_t> points = code_points(text);
  int width = 0;
  for (const char32_t c : points)
    if (FT_Load_Char(font.face, c, FT_LOAD_DEFAULT) == 0) width += static_cast<int>(font.face->glyph->advance.x >> 6);
  const int ascender = static_cast<int>(font.face->size->metrics.ascender >> 6);
  const int descender = static_cast<int>(font.face->size->metrics.descender >> 6);
  mask.width = width;
  mask.height = ascender - descender;
  if (mask.width <= 0 || mask.height <= 0) return {};
  mask.alpha.assign(static_cast<std::size_t>(mask.width) * mask.height, 0);
  int pen = 0;
  for (const char32_t c : points) {
    if (FT_Load_Char(font.face, c, FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot glyph = font.face->glyph;
    const FT_Bitmap& bitmap = glyph->bitmap;
    for (unsigned row = 0; row < bitmap.rows; ++row) {
      for (unsigned column = 0; column < bitmap.width; ++column) {
        const int x = pen + glyph->bitmap_left + static_cast<int>(column);
        const int y = ascender - glyph->bitmap_top + static_cast<int>(row);
        if (x < 0 || y < 0 || x >= mask.width || y >= mask.height) continue;
        const std::uint8_t value = bitmap.buffer[row * static_cast<unsigned>(bitmap.pitch) + column];
        mask.at(x, y) = std::max(mask.at(x, y), value);
      }
    }
    pen += static_cast<int>(glyph->advance.x >> 6);
  }
  return mask;
}

// A quarter turn anticlockwise: the text's start ends at the bottom.
TextMask turned(TextMask& mask) {
  TextMask out;
  out.width = mask.height;
  out.height = mask.width;
  out.alpha.assign(mask.alpha.size(), 0);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) out.at(y, mask.width - 1 - x) = mask.at(x, y);
  return out;
}

int anchored_start(int at, int extent, TextAnchor anchor) {
  switch (anchor) {
    case TextAnchor::kLeft:
      return at;
    case TextAnchor::kCenter:
      return at - extent / 2;
    case TextAnchor::kRight:
      return at - extent;
  }
  return at;
}

}  // namespace

const std::string& font_path() { return loaded_font().path; }

int text_width(const std::string& text, int pixel_height) {
  LoadedFont& font = loaded_font();
  std::lock_guard<std::mutex> lock(font.mutex);
  return render_mask(font, text, pixel_height).width;
}

void draw_text(RgbImage& image, const std::string& text, int x, int y, const TextStyle& style) {
  LoadedFont& font = loaded_font();
  TextMask mask;
  {
    std::lock_guard<std::mutex> lock(font.mutex);
    mask = render_mask(font, text, style.pixel_height);
  }
  if (mask.alpha.empty()) return;
  int left = 0, top = 0;
  if (style.vertical) {
    mask = turned(mask);
    left = x - mask.width / 2;
    // Along y the text runs upwards: its start (kLeft) is at the bottom.
    top = anchored_start(y, mask.height,
                         style.anchor == TextAnchor::kLeft    ? TextAnchor::kRight
                         : style.anchor == TextAnchor::kRight ? TextAnchor::kLeft
                                                              : TextAnchor::kCenter);
  } else {
    left = anchored_start(x, mask.width, style.anchor);
    top = y - mask.height / 2;
  }
  for (int my = 0; my < mask.height; ++my) {
    for (int mx = 0; mx < mask.width; ++mx) {
      const int a = mask.at(mx, my);
      const int px = left + mx, py = top + my;
      if (a == 0 || px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
      const Rgb under = image.at(px, py);
      Rgb blended;
      for (int c = 0; c < 3; ++c)
        blended[c] = static_cast<std::uint8_t>((under[c] * (255 - a) + style.color[c] * a) / 255);
      image.set(px, py, blended);
    }
  }
}

}  // namespace patchseg
