#include "host/descriptors/npy_reader.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <vector>

#include "host/core/error.hpp"
#include "host/descriptors/npy_writer.hpp"

using namespace patchseg;

namespace {

std::string npy_reader_test_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("patchseg_npy_reader_" + name)).string();
}

}  // namespace

TEST_CASE("read_npy_float32 reads what write_npy_float32 wrote", "[descriptors][npy]") {
  const std::string path = npy_reader_test_path("round_trip.npy");
  const std::vector<float> data = {0.0f, 1.5f, -2.0f, 3.25f, 1e-3f, 7.0f};
  write_npy_float32(path, data.data(), 3, 2);
  const NpyMatrix m = read_npy_float32(path);
  CHECK(m.rows == 3);
  CHECK(m.cols == 2);
  CHECK(m.values == data);
  std::filesystem::remove(path);
}

TEST_CASE("read_npy_float32 names the file and the problem", "[descriptors][npy]") {
  CHECK_THROWS_WITH(read_npy_float32(npy_reader_test_path("missing.npy")), Catch::Contains("cannot open"));
  const std::string path = npy_reader_test_path("bad.npy");
  { std::ofstream(path) << "not numpy"; }
  CHECK_THROWS_WITH(read_npy_float32(path), Catch::Contains(path) && Catch::Contains("bad magic"));
  const std::vector<float> data(6, 1.0f);
  write_npy_float32(path, data.data(), 2, 3);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 4);
  CHECK_THROWS_WITH(read_npy_float32(path), Catch::Contains("truncated .npy data"));
  std::string header = npy_float32_header(2, 3);
  header.replace(header.find("<f4"), 3, "<f8");
  { std::ofstream(path, std::ios::binary) << header; }
  CHECK_THROWS_AS(read_npy_float32(path), InputError);
  std::filesystem::remove(path);
}
