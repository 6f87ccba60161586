#pragma once
// Integers read from JSON headers, checked: nlohmann's get<T>() casts any
// number, with undefined behaviour for a fractional or out-of-range one
// (1e300), so file headers go through these instead.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "host/core/error.hpp"

namespace patchseg {

// `value` as a T; throws patchseg::Error naming `what` when it is not an
// integer in T's range.
template <typename T>
T json_integer(const nlohmann::json& value, const std::string& what) {
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (std::in_range<T>(v)) return static_cast<T>(v);
  } else if (value.is_number_integer()) {
    const auto v = value.get<std::int64_t>();
    if (std::in_range<T>(v)) return static_cast<T>(v);
  }
  throw Error(what + " is not an integer in the range of its type: " + value.dump());
}

// The integer `key` of the object `j` (nlohmann's out_of_range when absent).
template <typename T>
T json_integer_at(const nlohmann::json& j, const char* key) {
  return json_integer<T>(j.at(key), std::string("\"") + key + "\"");
}

}  // namespace patchseg
