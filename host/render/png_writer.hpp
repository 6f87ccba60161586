#pragma once
// Writes an RgbImage as an 8-bit RGB PNG file with libpng.

#include <string>

#include "host/render/rgb_image.hpp"

namespace patchseg {

// Written atomically, its folder made when missing; throws InputError naming
// `path` when the file cannot be written.
void write_png(const RgbImage& image, const std::string& path);

}  // namespace patchseg
