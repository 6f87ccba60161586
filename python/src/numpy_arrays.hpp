#pragma once
// NumPy arrays over C++ buffers without copies: each array keeps the object
// that owns its buffer alive through a capsule (its `base`), so a result's
// labels or a mesh's positions reach Python as they were computed.

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstddef>
#include <memory>
#include <utility>

namespace patchseg::python {

namespace nb = nanobind;

// A read-only array of `rows` (x `cols` when cols > 0) values of T at `data`,
// whose buffer `owner` holds.
template <typename T>
nb::ndarray<nb::numpy, const T> array_view(const T* data, std::size_t rows, std::size_t cols,
                                           std::shared_ptr<const void> owner) {
  auto* held = new std::shared_ptr<const void>(std::move(owner));
  nb::capsule capsule(held, [](void* p) noexcept { delete static_cast<std::shared_ptr<const void>*>(p); });
  const std::size_t shape[2] = {rows, cols};
  return nb::ndarray<nb::numpy, const T>(data, cols > 0 ? 2 : 1, shape, capsule);
}

// The array of `values` (anything with data() of T), moved onto the heap and
// owned by the array.
template <typename T, typename Values>
nb::ndarray<nb::numpy, const T> owning_array(Values&& values, std::size_t rows, std::size_t cols = 0) {
  auto held = std::make_shared<std::decay_t<Values>>(std::forward<Values>(values));
  const T* data = held->data();
  return array_view<T>(data, rows, cols, std::move(held));
}

}  // namespace patchseg::python
