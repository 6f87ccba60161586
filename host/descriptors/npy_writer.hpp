#pragma once
// Writes a row-major float32 matrix as a NumPy .npy file (format version 1.0:
// magic "\x93NUMPY", version bytes 1 0, a little-endian uint16 header length,
// an ASCII dict {'descr': '<f4', 'fortran_order': False, 'shape': (rows, cols), }
// padded with spaces and ended by '\n' so that the data starts at a multiple of
// 64 bytes, then rows * cols little-endian float32 values).

#include <cstddef>
#include <string>

namespace patchseg {

// The complete header (magic, version, length, dict, padding) for a
// rows x cols float32 C-order array.
std::string npy_float32_header(std::size_t rows, std::size_t cols);

// Writes atomically (write_file_atomically), so readers never see a
// partial file. Throws patchseg::InputError naming the path when writing fails.
void write_npy_float32(const std::string& path, const float* data, std::size_t rows, std::size_t cols);

}  // namespace patchseg
