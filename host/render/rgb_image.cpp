#include "host/render/rgb_image.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "host/core/error.hpp"

namespace patchseg {

RgbImage::RgbImage(int w, int h, Rgb fill) : width(w), height(h) {
  if (w <= 0 || h <= 0) throw Error("an image's size must be positive");
  pixels.resize(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < pixels.size(); i += 3) std::copy(fill.begin(), fill.end(), pixels.begin() + i);
}

Rgb RgbImage::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  return {pixels[i], pixels[i + 1], pixels[i + 2]};
}

void RgbImage::set(int x, int y, Rgb color) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  std::copy(color.begin(), color.end(), pixels.begin() + i);
}

void draw_line(RgbImage& image, Eigen::Vector2d a, Eigen::Vector2d b, Rgb color) {
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * length)));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
    image.set(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())), color);
  }
}

void fill_triangle(RgbImage& image, Eigen::Vector2d a, Eigen::Vector2d b, Eigen::Vector2d c, Rgb color) {
  const double det = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  if (det == 0.0) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
  const int x1 = std::min(image.width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
  const int y1 = std::min(image.height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d q = Eigen::Vector2d(x + 0.5, y + 0.5) - a;
      const double l1 = (q.x() * (c - a).y() - q.y() * (c - a).x()) / det;
      const double l2 = ((b - a).x() * q.y() - (b - a).y() * q.x()) / det;
      if (l1 >= 0 && l2 >= 0 && l1 + l2 <= 1) image.set(x, y, color);
    }
}

void draw_circle(RgbImage& image, Eigen::Vector2d center, double radius, Rgb color) {
  const int steps = std::max(16, static_cast<int>(std::ceil(2.0 * std::numbers::pi * radius * 2.0)));
  Eigen::Vector2d prev = center + Eigen::Vector2d(radius, 0.0);
  for (int i = 1; i <= steps; ++i) {
    const double t = 2.0 * std::numbers::pi * i / steps;
    const Eigen::Vector2d p = center + radius * Eigen::Vector2d(std::cos(t), std::sin(t));
    draw_line(image, prev, p, color);
    prev = p;
  }
}

void blit(RgbImage& target, const RgbImage& source, int x, int y) {
  for (int j = 0; j < source.height; ++j)
    for (int i = 0; i < source.width; ++i) target.set(x + i, y + j, source.at(i, j));
}

}  // namespace patchseg
