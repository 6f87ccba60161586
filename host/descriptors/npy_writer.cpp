#include "host/descriptors/npy_writer.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"

namespace patchseg {

static_assert(std::endian::native == std::endian::little, "npy_writer writes '<f4' from memory");

std::string npy_float32_header(std::size_t rows, std::size_t cols) {
  std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(rows) + ", " +
                     std::to_string(cols) + "), }";
  constexpr std::size_t kPrefix = 10;  // magic (6) + version (2) + header length (2)
  constexpr std::size_t kAlign = 64;
  const std::size_t unpadded = kPrefix + dict.size() + 1;  // + '\n'
  const std::size_t total = (unpadded + kAlign - 1) / kAlign * kAlign;
  dict.append(total - unpadded, ' ');
  dict.push_back('\n');
  const std::size_t length = dict.size();
  if (length > 0xFFFF) throw Error("npy header too long");
  std::string header = "\x93NUMPY";
  header.push_back('\x01');
  header.push_back('\x00');
  header.push_back(static_cast<char>(length & 0xFF));
  header.push_back(static_cast<char>((length >> 8) & 0xFF));
  return header + dict;
}

void write_npy_float32(const std::string& path, const float* data, std::size_t rows, std::size_t cols) {
  const std::string header = npy_float32_header(rows, cols);
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        out.write(header.data(), static_cast<std::streamsize>(header.size()));
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(rows * cols * sizeof(float)));
      },
      true);
}

}  // namespace patchseg
