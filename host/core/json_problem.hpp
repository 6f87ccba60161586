#pragma once
// What a JSON parser's exception says about a file, for a user: without the
// library's "[json.exception.parse_error.101] " tag, and made printable, since
// the parser quotes the bytes it last read from the file.

#include <nlohmann/json.hpp>
#include <string>

#include "host/core/message_text.hpp"

namespace patchseg {

// The longest JSON problem, in bytes, a message quotes.
constexpr std::size_t kMaxJsonProblemBytes = 200;

inline std::string json_problem(const nlohmann::json::exception& e) {
  std::string what = e.what();
  if (what.rfind("[json.exception.", 0) == 0) {
    const std::size_t end = what.find("] ");
    if (end != std::string::npos) what.erase(0, end + 2);
  }
  return printable(what, kMaxJsonProblemBytes);
}

}  // namespace patchseg
