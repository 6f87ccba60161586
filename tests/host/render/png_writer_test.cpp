#include <catch2/catch.hpp>

#include <png.h>

#include <cstdio>
#include <filesystem>

#include "host/core/error.hpp"
#include "host/render/png_writer.hpp"

using namespace patchseg;

namespace {

// Reads an 8-bit RGB PNG back with libpng's simplified API.
RgbImage read_png(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_file(&image, path.c_str()));
  image.format = PNG_FORMAT_RGB;
  RgbImage out(static_cast<int>(image.width), static_cast<int>(image.height));
  REQUIRE(png_image_finish_read(&image, nullptr, out.pixels.data(), 0, nullptr));
  return out;
}

}  // namespace

TEST_CASE("a written PNG reads back pixel for pixel", "[render]") {
  RgbImage image(5, 3, {10, 20, 30});
  image.set(0, 0, {255, 0, 0});
  image.set(4, 2, {0, 255, 7});
  image.set(9, 9, {1, 2, 3});  // outside: ignored
  const std::string path = (std::filesystem::temp_directory_path() / "patchseg_png_writer_test.png").string();
  write_png(image, path);
  const RgbImage back = read_png(path);
  std::filesystem::remove(path);
  CHECK(back.width == 5);
  CHECK(back.height == 3);
  CHECK(back.pixels == image.pixels);
}

TEST_CASE("a PNG's missing folder is made; a file in its way throws InputError", "[render]") {
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "patchseg_png_writer_test_folder";
  std::filesystem::remove_all(root);
  write_png(RgbImage(2, 2), (root / "made" / "x.png").string());
  CHECK(read_png((root / "made" / "x.png").string()).width == 2);
  CHECK_THROWS_AS(write_png(RgbImage(2, 2), (root / "made" / "x.png" / "y.png").string()), InputError);
  std::filesystem::remove_all(root);
}
