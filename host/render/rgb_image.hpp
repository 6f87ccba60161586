#pragma once
// An 8-bit RGB raster image and the few 2D drawing primitives the pictures
// need (pixels, lines, filled triangles, circles).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace patchseg {

using Rgb = std::array<std::uint8_t, 3>;

struct RgbImage {
  int width = 0;
  int height = 0;
  // height x width x 3, row-major, row 0 at the top.
  std::vector<std::uint8_t> pixels;

  RgbImage() = default;
  RgbImage(int w, int h, Rgb fill = {255, 255, 255});

  Rgb at(int x, int y) const;
  // Pixels outside the image are ignored.
  void set(int x, int y, Rgb color);
};

// Lines and shapes in pixel coordinates (x right, y down), clipped to the image.
void draw_line(RgbImage& image, Eigen::Vector2d a, Eigen::Vector2d b, Rgb color);
void fill_triangle(RgbImage& image, Eigen::Vector2d a, Eigen::Vector2d b, Eigen::Vector2d c, Rgb color);
void draw_circle(RgbImage& image, Eigen::Vector2d center, double radius, Rgb color);

// Copies `source` into `target` with its top-left corner at (x, y).
void blit(RgbImage& target, const RgbImage& source, int x, int y);

}  // namespace patchseg
