#include "nn/grid_mirror.hpp"

#include <algorithm>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

GridMirror::GridMirror(cl::DeviceContext& context)
    : context_(&context), kernel_(context.kernel("nn/mirror_rows.cl", "mirror_rows")) {}

void GridMirror::mirror(Tensor& batch, const std::vector<std::int32_t>& flags) {
  const Shape& shape = batch.shape();
  if (flags.size() != static_cast<std::size_t>(shape.n)) {
    throw Error("grid mirror: " + std::to_string(flags.size()) + " flags for " + std::to_string(shape.n) + " samples");
  }
  if (shape.h != shape.w) throw Error("grid mirror: grids of " + shape.str() + " are not square");
  const std::size_t pairs = static_cast<std::size_t>(shape.n) * shape.c * (shape.h / 2) * shape.w;
  if (pairs == 0 || std::none_of(flags.begin(), flags.end(), [](std::int32_t f) { return f != 0; })) return;
  if (flags_.size() < flags.size()) flags_ = cl::Buffer<std::int32_t>(*context_, flags.size(), CL_MEM_READ_ONLY);
  flags_.write(flags.data(), flags.size());
  PATCHSEG_CL_CHECK(kernel_.setArg(0, batch.handle()));
  PATCHSEG_CL_CHECK(kernel_.setArg(1, flags_.handle()));
  PATCHSEG_CL_CHECK(kernel_.setArg(2, shape.c));
  PATCHSEG_CL_CHECK(kernel_.setArg(3, shape.h));
  PATCHSEG_CL_CHECK(kernel_.setArg(4, static_cast<int>(pairs)));
  context_->enqueue_1d(kernel_, pairs);
}

void GridMirror::mirror_all(Tensor& batch) {
  mirror(batch, std::vector<std::int32_t>(static_cast<std::size_t>(batch.shape().n), 1));
}

}  // namespace patchseg::nn
