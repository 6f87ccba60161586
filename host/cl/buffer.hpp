#pragma once
// Buffer<T>: a typed device buffer of `size()` elements of T, owned (RAII via
// ::cl::Buffer reference counting) and sized in elements, not bytes. Every
// transfer checks its element range against the buffer and throws
// patchseg::Error naming both sizes when it does not fit; allocations larger
// than the device's CL_DEVICE_MAX_MEM_ALLOC_SIZE throw DeviceError.
// Transfers are blocking and go through the context's in-order queue.

#include <CL/opencl.hpp>

#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include "host/cl/cl_check.hpp"
#include "host/cl/device_context.hpp"
#include "host/core/error.hpp"

namespace patchseg::cl {

template <typename T>
class Buffer {
  static_assert(std::is_trivially_copyable_v<T>, "device buffers hold plain data");

 public:
  Buffer() = default;
  // An uninitialised buffer of `count` elements. A zero-sized buffer is
  // allowed (OpenCL is given one element so the handle stays valid).
  Buffer(DeviceContext& context, std::size_t count, cl_mem_flags flags = CL_MEM_READ_WRITE)
      : context_(&context), size_(count) {
    const std::size_t bytes = (count ? count : 1) * sizeof(T);
    if (bytes > context.info().max_alloc_bytes) {
      throw DeviceError("buffer of " + std::to_string(bytes) + " bytes exceeds " + "CL_DEVICE_MAX_MEM_ALLOC_SIZE (" +
                        std::to_string(context.info().max_alloc_bytes) + " bytes) of device \"" + context.info().name +
                        "\"");
    }
    buffer_ = PATCHSEG_CL_CHECK(::cl::Buffer(context.context(), flags, bytes));
  }
  // A buffer holding a copy of `host`.
  Buffer(DeviceContext& context, const std::vector<T>& host, cl_mem_flags flags = CL_MEM_READ_WRITE)
      : Buffer(context, host.size(), flags) {
    write(host);
  }

  std::size_t size() const { return size_; }
  std::size_t bytes() const { return size_ * sizeof(T); }
  bool empty() const { return size_ == 0; }
  const ::cl::Buffer& handle() const { return buffer_; }
  cl_mem get() const { return buffer_(); }
  DeviceContext& context() const { return *context_; }

  // Copies `count` elements from `data` to elements [offset, offset + count).
  void write(const T* data, std::size_t count, std::size_t offset = 0) {
    check_range("write", count, offset);
    if (count == 0) return;
    PATCHSEG_CL_CHECK(
        context_->queue().enqueueWriteBuffer(buffer_, CL_TRUE, offset * sizeof(T), count * sizeof(T), data));
  }
  // Copies the whole buffer from `host`, whose size must equal size().
  void write(const std::vector<T>& host) {
    check_equal("write", host.size());
    write(host.data(), host.size());
  }
  // Copies elements [offset, offset + count) to `data`.
  void read(T* data, std::size_t count, std::size_t offset = 0) const {
    check_range("read", count, offset);
    if (count == 0) return;
    PATCHSEG_CL_CHECK(
        context_->queue().enqueueReadBuffer(buffer_, CL_TRUE, offset * sizeof(T), count * sizeof(T), data));
  }
  std::vector<T> read() const {
    std::vector<T> host(size_);
    read(host.data(), size_);
    return host;
  }
  // Sets every element to `value` (clEnqueueFillBuffer).
  void fill(const T& value) {
    if (size_ == 0) return;
    PATCHSEG_CL_CHECK(context_->queue().enqueueFillBuffer(buffer_, value, 0, bytes()));
  }
  // Copies all of `other`, which must have the same size.
  void copy_from(const Buffer& other) {
    check_equal("copy", other.size());
    if (size_ == 0) return;
    PATCHSEG_CL_CHECK(context_->queue().enqueueCopyBuffer(other.buffer_, buffer_, 0, 0, bytes()));
  }

 private:
  void check_range(const char* what, std::size_t count, std::size_t offset) const {
    if (context_ == nullptr && count != 0) throw Error(std::string(what) + " on an unallocated buffer");
    if (offset > size_ || count > size_ - offset) {
      throw Error(std::string("buffer ") + what + " of elements [" + std::to_string(offset) + ", " +
                  std::to_string(offset + count) + ") is outside a buffer of " + std::to_string(size_) + " elements");
    }
  }
  void check_equal(const char* what, std::size_t count) const {
    if (count != size_) {
      throw Error(std::string("buffer ") + what + " of " + std::to_string(count) + " elements into a buffer of " +
                  std::to_string(size_) + " elements");
    }
  }

  DeviceContext* context_ = nullptr;
  std::size_t size_ = 0;
  ::cl::Buffer buffer_;
};

}  // namespace patchseg::cl
