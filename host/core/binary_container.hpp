#pragma once
// One binary container for every file kind PatchSeg writes (checkpoints,
// preprocess cache entries): a fixed preamble, a JSON header with an array
// directory, and the arrays themselves, each starting on a 64-byte boundary
// of the file, so that a reader copies (or could map) them without touching
// their elements. Layout, all little-endian (docs/CHECKPOINT.md and
// docs/CACHE.md give it field by field):
//
//   offset  size  field
//   0       8     magic, chosen per file kind (ContainerFormat::magic)
//   8       4     u32 format version of the file kind
//   12      4     u32 flags, 0 (no flag is defined)
//   16      8     u64 header bytes H
//   24      8     u64 payload bytes P
//   32      8     u64 checksum of the H + P bytes that follow:
//                 fnv1a64_words (host/core/fnv1a.hpp)
//   40      H     JSON header, padded with spaces so that 40 + H is a
//                 multiple of kContainerAlignment
//   40 + H  P     payload: the arrays at the offsets of the header's
//                 "arrays" directory, zero bytes between them
//
// The file is exactly 40 + H + P bytes. The header is a JSON object: the file
// kind's own keys and "arrays", a list of {"name", "type" ("float32" or
// "int32"), "count" (elements), "offset" (bytes from the payload start, a
// multiple of kContainerAlignment)}.
//
// Version 1 of every kind (the release before this container) has the same
// preamble, a byte-wise FNV-1a 64 checksum (fnv1a64), and neither an array
// directory nor alignment: its header
// describes its payload in a kind-specific way, which the kind translates
// into a directory (ContainerFormat::version1_arrays); the reader then checks
// and serves its arrays exactly as those of the current layout.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace patchseg {

inline constexpr std::size_t kContainerPreambleBytes = 40;
// Alignment, in bytes of the file, of the payload and of every array in it.
inline constexpr std::size_t kContainerAlignment = 64;
// The first format version written in the container layout; version 1 is the
// legacy layout.
inline constexpr std::uint32_t kFirstContainerVersion = 2;

// The checksum a file of format `version` stores at offset 32, of the `size`
// bytes after the preamble: fnv1a64 for version 1, fnv1a64_words after.
std::uint64_t container_checksum(std::uint32_t version, const void* data, std::size_t size);

enum class ContainerElement { kFloat32, kInt32 };

// "float32", "int32".
const char* container_element_name(ContainerElement type);

// One entry of the array directory.
struct ContainerArray {
  std::string name;
  ContainerElement type = ContainerElement::kFloat32;
  std::uint64_t count = 0;   // elements
  std::uint64_t offset = 0;  // bytes from the payload start
};

// What a file kind chooses.
struct ContainerFormat {
  std::array<char, 8> magic{};
  // The kind in words, for messages: "checkpoint", "cache entry".
  std::string description;
  // The version the writer emits (>= kFirstContainerVersion); the reader
  // takes kFirstContainerVersion..version in the container layout.
  std::uint32_t version = kFirstContainerVersion;
  // The array directory of a version-1 file from its parsed header and its
  // payload size (throws patchseg::Error when the header does not describe
  // a payload); empty: version 1 is refused.
  std::function<std::vector<ContainerArray>(const nlohmann::json& header, std::uint64_t payload_bytes)> version1_arrays;
};

// Collects a header and arrays, then writes them as one file, atomically
// (host/core/atomic_file.hpp). The arrays are not copied: their data must
// stay valid until write() returns.
class BinaryContainerWriter {
 public:
  // `header`: a JSON object without an "arrays" key.
  explicit BinaryContainerWriter(nlohmann::json header);

  // Adds the array `name` (unique) of `count` elements at `data`.
  void add_array(const std::string& name, const float* data, std::size_t count);
  void add_array(const std::string& name, const std::int32_t* data, std::size_t count);

  // Writes the file in `format` (its version at least kFirstContainerVersion:
  // version 1 is only read); throws InputError naming `path` when it cannot.
  void write(const std::string& path, const ContainerFormat& format) const;

 private:
  void add(const std::string& name, ContainerElement type, const void* data, std::size_t count);

  struct Pending {
    ContainerArray array;
    const void* data;
  };
  nlohmann::json header_;
  std::vector<Pending> arrays_;
  std::uint64_t payload_bytes_ = 0;
};

// A container read whole and verified: magic, version, flags, sizes (a
// short file is reported as truncated), checksum, the header's JSON and
// every array's type and bounds. Every failure is an InputError naming the
// file and the problem.
class BinaryContainer {
 public:
  static BinaryContainer read(const std::string& path, const ContainerFormat& format);

  const std::string& path() const { return path_; }
  std::uint32_t version() const { return version_; }
  // The file kind's header keys ("arrays" removed).
  const nlohmann::json& header() const { return header_; }
  const std::vector<ContainerArray>& arrays() const { return arrays_; }
  // The directory entry `name`, or null.
  const ContainerArray* find(const std::string& name) const;

  // The values of the array `name`, copied out in one memcpy; throws
  // InputError when there is no such array or it holds another type.
  std::vector<float> float_array(const std::string& name) const;
  std::vector<std::int32_t> int32_array(const std::string& name) const;

 private:
  BinaryContainer() = default;
  const ContainerArray& expect(const std::string& name, ContainerElement type) const;

  std::string path_;
  std::uint32_t version_ = 0;
  nlohmann::json header_;
  std::vector<ContainerArray> arrays_;
  std::unique_ptr<char[]> bytes_;  // header and payload, as in the file
  std::size_t payload_start_ = 0;  // in bytes_
};

}  // namespace patchseg
