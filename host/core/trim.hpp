#pragma once
// Whitespace trimming for the line-based text formats (label files, device
// specs, tuner output).

#include <string>

namespace patchseg {

// `s` without its leading and trailing spaces, tabs, CRs and LFs.
inline std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

}  // namespace patchseg
