#include "nn/tensor.hpp"

#include "host/core/error.hpp"

namespace patchseg::nn {

std::string Shape::str() const {
  return std::to_string(n) + "x" + std::to_string(c) + "x" + std::to_string(h) + "x" + std::to_string(w);
}

namespace {
void check_dimensions(const Shape& shape) {
  if (shape.n < 0 || shape.c < 0 || shape.h < 0 || shape.w < 0) {
    throw Error("tensor shape " + shape.str() + " has a negative dimension");
  }
}
}  // namespace

Tensor::Tensor(cl::DeviceContext& context, Shape shape) : context_(&context), shape_(shape) {
  check_dimensions(shape);
  buffer_ = cl::Buffer<float>(context, shape.count());
}

Tensor::Tensor(cl::DeviceContext& context, Shape shape, const std::vector<float>& values) : Tensor(context, shape) {
  upload(values);
}

cl::DeviceContext& Tensor::context() const {
  if (context_ == nullptr) throw Error("tensor is not allocated");
  return *context_;
}

void Tensor::reshape(Shape shape) {
  check_dimensions(shape);
  if (shape.count() != shape_.count()) {
    throw Error("cannot reshape tensor " + shape_.str() + " to " + shape.str());
  }
  shape_ = shape;
}

void Tensor::ensure(cl::DeviceContext& context, Shape shape) {
  check_dimensions(shape);
  if (context_ != &context || buffer_.size() != shape.count()) {
    *this = Tensor(context, shape);
  } else {
    shape_ = shape;
  }
}

void require_shape(const Shape& got, const Shape& expected, const std::string& what) {
  if (!(got == expected)) {
    throw Error(what + ": expected shape " + expected.str() + ", got " + got.str());
  }
}

}  // namespace patchseg::nn
