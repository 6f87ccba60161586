#pragma once
// An enum's names on the command line, in files and in messages: one table per
// enum gives both directions, and the error for an unknown name lists them all.

#include <cstddef>
#include <string>

#include "host/core/error.hpp"

namespace patchseg {

template <typename T>
struct NamedValue {
  T value;
  const char* name;
};

template <typename T, std::size_t N>
const char* name_of(const NamedValue<T> (&table)[N], T value) {
  for (const NamedValue<T>& entry : table)
    if (entry.value == value) return entry.name;
  return "unknown";
}

// `what` names the kind of value in the error, e.g. "GEMM backend".
template <typename T, std::size_t N>
T value_named(const NamedValue<T> (&table)[N], const std::string& name, const char* what) {
  for (const NamedValue<T>& entry : table)
    if (name == entry.name) return entry.value;
  std::string expected;
  for (std::size_t i = 0; i < N; ++i) expected += std::string(i == 0 ? "" : i + 1 == N ? " or " : ", ") + table[i].name;
  throw Error("unknown " + std::string(what) + " '" + name + "' (expected " + expected + ")");
}

}  // namespace patchseg
