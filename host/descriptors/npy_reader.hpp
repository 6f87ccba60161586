#pragma once
// Reads a two-dimensional float32 NumPy .npy file as npy_writer.hpp writes it
// (format 1.0 or 2.0, descr '<f4', C order, shape (rows, cols)): what
// `patchseg segment --probabilities` and `patchseg features` leave behind.

#include <cstddef>
#include <string>
#include <vector>

namespace patchseg {

struct NpyMatrix {
  std::size_t rows = 0, cols = 0;
  std::vector<float> values;  // rows * cols, row-major
};

// Throws InputError naming the path when the file is missing, not a .npy
// file, of another element type, order or rank, or shorter than its shape.
NpyMatrix read_npy_float32(const std::string& path);

}  // namespace patchseg
