#pragma once
// What the benchmarks share for their JSON-lines output.

#include <string>

namespace patchseg::bench {

// `s` as the inside of a JSON string: quotes and backslashes escaped,
// control characters dropped (device and driver names carry no others).
inline std::string json_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out;
}

}  // namespace patchseg::bench
