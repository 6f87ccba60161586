#pragma once
// Tensor: a float device buffer with an NCHW shape (batch, channels, height,
// width), row-major with w fastest. Matrices are tensors with h = w = 1
// (N x C); the layers interpret shapes as documented in each header.

#include <cstddef>
#include <string>
#include <vector>

#include "host/cl/buffer.hpp"
#include "host/cl/device_context.hpp"

namespace patchseg::nn {

struct Shape {
  int n = 1;  // batch
  int c = 1;  // channels (features for matrices)
  int h = 1;  // rows
  int w = 1;  // columns
  std::size_t count() const { return static_cast<std::size_t>(n) * c * h * w; }
  // Elements per sample: c * h * w.
  std::size_t sample_size() const { return static_cast<std::size_t>(c) * h * w; }
  std::string str() const;  // "2x3x32x32"
  friend bool operator==(const Shape&, const Shape&) = default;
};

class Tensor {
 public:
  Tensor() = default;
  // Uninitialised contents. Throws patchseg::Error on a negative dimension.
  Tensor(cl::DeviceContext& context, Shape shape);
  // A copy of `values` (size must be shape.count()).
  Tensor(cl::DeviceContext& context, Shape shape, const std::vector<float>& values);

  const Shape& shape() const { return shape_; }
  std::size_t size() const { return shape_.count(); }
  bool allocated() const { return context_ != nullptr; }
  cl::DeviceContext& context() const;
  cl::Buffer<float>& buffer() { return buffer_; }
  const cl::Buffer<float>& buffer() const { return buffer_; }
  const ::cl::Buffer& handle() const { return buffer_.handle(); }

  void upload(const std::vector<float>& values) { buffer_.write(values); }
  std::vector<float> download() const { return buffer_.read(); }
  void fill(float value) { buffer_.fill(value); }
  // Same elements, another shape of equal count (no copy).
  void reshape(Shape shape);
  // Makes this a tensor of `shape` on `context`, reallocating only when the
  // element count or the context changes (contents then undefined).
  void ensure(cl::DeviceContext& context, Shape shape);

 private:
  cl::DeviceContext* context_ = nullptr;
  Shape shape_{0, 0, 0, 0};
  cl::Buffer<float> buffer_;
};

// Throws patchseg::Error "<what>: expected shape A, got B" unless equal.
void require_shape(const Shape& got, const Shape& expected, const std::string& what);

}  // namespace patchseg::nn
