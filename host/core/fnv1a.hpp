#pragma once
// 64-bit FNV-1a: the checksum of checkpoints and caches and the key of the
// program cache. Not cryptographic; it detects corruption, not tampering.

#include <cstddef>
#include <cstdint>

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

}  // namespace patchseg
