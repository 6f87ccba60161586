#pragma once
// A block of per-vertex descriptor channels before normalization.

#include <Eigen/Core>

namespace patchseg {

// #V by C, row-major: row v holds vertex v's C channels of one descriptor kind.
using DescriptorBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace patchseg
