#pragma once
// 64-bit FNV-1a: the checksum of checkpoints and caches (host/core/binary_container.hpp)
// and the key of the program cache. Not cryptographic; it detects corruption,
// not tampering.

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace patchseg {

inline constexpr std::uint64_t kFnv1aOffsetBasis = 14695981039346656037ull;

// FNV-1a of `size` bytes, continuing from `hash` (the offset basis for a fresh hash).
inline std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t hash = kFnv1aOffsetBasis) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 1099511628211ull;  // FNV-1a 64-bit prime
  }
  return hash;
}

// FNV-1a's step applied to 64-bit little-endian words instead of bytes (8
// times fewer multiplications: about 1 GB/s where fnv1a64 reads 150 MB/s),
// the last `size` % 8 bytes one by one as in fnv1a64. Each step is a
// bijection of the word, so any single changed word changes the result.
inline std::uint64_t fnv1a64_words(const void* data, std::size_t size, std::uint64_t hash = kFnv1aOffsetBasis) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  const std::size_t words = size / 8;
  for (std::size_t i = 0; i < words; ++i) {
    std::uint64_t word;
    std::memcpy(&word, bytes + 8 * i, 8);  // little-endian hosts only (the file formats are)
    hash ^= word;
    hash *= 1099511628211ull;
  }
  return fnv1a64(bytes + 8 * words, size % 8, hash);
}

}  // namespace patchseg
