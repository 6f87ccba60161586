#pragma once
// Pieces of the messages a user reads: a file's bytes made printable, and
// counts with their nouns in proper English.

#include <cstddef>
#include <string>
#include <string_view>

namespace patchseg {

// The longest quote of a file's content, in input bytes, that a message holds.
constexpr std::size_t kMaxQuotedBytes = 40;

// `text` (bytes read from a file) as printable ASCII: a control or non-ASCII
// byte becomes \xNN and a backslash \\, so a hostile file cannot write
// escape sequences to the terminal; text past `max_bytes` is cut and "..." added.
std::string printable(std::string_view text, std::size_t max_bytes = kMaxQuotedBytes);

// "1 vertex", "2 vertices": `count` and the noun that agrees with it.
std::string count_of(std::size_t count, std::string_view singular, std::string_view plural);

// The noun that agrees with `count`, without the count.
inline std::string_view noun_for(std::size_t count, std::string_view singular, std::string_view plural) {
  return count == 1 ? singular : plural;
}

// A byte count as a user reads it: "512 bytes", "3.2 MiB", "1.5 GiB".
std::string byte_size_text(double bytes);

}  // namespace patchseg
