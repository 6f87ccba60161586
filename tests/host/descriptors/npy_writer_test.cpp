#include "host/descriptors/npy_writer.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "host/core/error.hpp"

using namespace patchseg;
namespace fs = std::filesystem;

TEST_CASE("the npy header is version 1.0, 64-byte aligned and describes the array", "[descriptors][npy]") {
  for (std::size_t rows : {std::size_t{0}, std::size_t{1}, std::size_t{12345678}}) {
    const std::string h = npy_float32_header(rows, 31);
    CHECK(h.size() % 64 == 0);
    CHECK(h.compare(0, 6, "\x93NUMPY") == 0);
    CHECK(h[6] == 1);
    CHECK(h[7] == 0);
    const std::size_t length = static_cast<unsigned char>(h[8]) | (static_cast<unsigned char>(h[9]) << 8);
    CHECK(length + 10 == h.size());
    CHECK(h.back() == '\n');
    CHECK(h.find("{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(rows) + ", 31), }") == 10);
  }
}

TEST_CASE("write_npy_float32 writes header and data and leaves no temporary", "[descriptors][npy]") {
  const fs::path path = fs::temp_directory_path() / "patchseg_npy_writer_test.npy";
  const std::vector<float> data = {0.0f, 1.5f, -2.0f, 3.25f, 1e-3f, 7.0f};
  write_npy_float32(path.string(), data.data(), 2, 3);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = npy_float32_header(2, 3);
  REQUIRE(bytes.size() == header.size() + data.size() * sizeof(float));
  CHECK(bytes.compare(0, header.size(), header) == 0);
  std::vector<float> back(data.size());
  std::memcpy(back.data(), bytes.data() + header.size(), back.size() * sizeof(float));
  CHECK(back == data);
  CHECK_FALSE(fs::exists(path.string() + ".tmp"));
  fs::remove(path);
}

TEST_CASE("write_npy_float32 names the path when it cannot write", "[descriptors][npy]") {
  // Its folder cannot be made: a file of that name is in the way.
  const fs::path blocker = fs::temp_directory_path() / "patchseg_npy_writer_test_blocker";
  std::ofstream(blocker) << "a file\n";
  const std::string path = (blocker / "out.npy").string();
  const float x = 1.0f;
  CHECK_THROWS_WITH(write_npy_float32(path, &x, 1, 1), Catch::Contains(path));
}
