#include "host/descriptors/npy_reader.hpp"

#include <bit>
#include <cstdint>
#include <fstream>
#include <regex>

#include "host/core/error.hpp"

namespace patchseg {

static_assert(std::endian::native == std::endian::little, "npy_reader reads '<f4' into memory");

NpyMatrix read_npy_float32(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the .npy file");
  char prefix[8] = {};
  in.read(prefix, sizeof prefix);
  if (!in || std::string(prefix, 6) != "\x93NUMPY") throw InputError(path, "not a NumPy .npy file (bad magic)");
  const int major = static_cast<unsigned char>(prefix[6]);
  if (major != 1 && major != 2)
    throw InputError(path, ".npy format version " + std::to_string(major) + " is not supported (1 or 2)");
  const int length_bytes = major == 1 ? 2 : 4;
  unsigned char length_field[4] = {};
  in.read(reinterpret_cast<char*>(length_field), length_bytes);
  std::uint32_t length = 0;
  for (int i = length_bytes - 1; i >= 0; --i) length = (length << 8) | length_field[i];
  std::string dict(length, '\0');
  in.read(dict.data(), length);
  if (!in) throw InputError(path, "truncated .npy header");
  if (dict.find("'descr': '<f4'") == std::string::npos)
    throw InputError(path, "the .npy array is not little-endian float32 ('<f4')");
  if (dict.find("'fortran_order': False") == std::string::npos)
    throw InputError(path, "the .npy array is not in C order");
  std::smatch shape;
  if (!std::regex_search(dict, shape, std::regex(R"('shape': \((\d+), (\d+)\))")))
    throw InputError(path, "the .npy array is not two-dimensional");
  NpyMatrix m;
  m.rows = std::stoull(shape[1].str());
  m.cols = std::stoull(shape[2].str());
  m.values.resize(m.rows * m.cols);
  in.read(reinterpret_cast<char*>(m.values.data()), static_cast<std::streamsize>(m.values.size() * sizeof(float)));
  if (in.gcount() != static_cast<std::streamsize>(m.values.size() * sizeof(float)))
    throw InputError(path, "truncated .npy data: " + std::to_string(m.rows) + " x " + std::to_string(m.cols) +
                               " float32 values announced");
  return m;
}

}  // namespace patchseg
