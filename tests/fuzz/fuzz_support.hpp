#pragma once
// What every fuzz target shares: the readers take paths, so the input bytes
// go to a file in a per-process scratch folder (on /dev/shm when there is
// one, else the system temp folder), removed when the process exits.
// patchseg::Error (InputError included) is a reader's clean refusal; any
// other exception escapes the target and is a bug in the reader.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "host/core/binary_container.hpp"
#include "host/core/error.hpp"

namespace patchseg::fuzz {

class ScratchDir {
 public:
  ScratchDir() {
    std::error_code ec;
    const std::filesystem::path shm = "/dev/shm";
    const std::filesystem::path base =
        std::filesystem::is_directory(shm, ec) ? shm : std::filesystem::temp_directory_path();
    path_ = base / ("patchseg-fuzz-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_, ec);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// This process's scratch folder, created on first use.
inline const std::filesystem::path& scratch_dir() {
  static const ScratchDir dir;
  return dir.path();
}

// Writes `size` bytes to `path` (its folder must exist), replacing the file.
inline void write_bytes(const std::filesystem::path& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw std::runtime_error("fuzz harness: cannot write " + path.string());
}

// Writes the input to scratch_dir()/name and returns the file's path.
inline std::string write_input_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = scratch_dir() / name;
  write_bytes(path, data, size);
  return path.string();
}

// Runs `read`, accepting patchseg::Error as the reader's clean refusal.
template <typename Read>
void expect_clean(Read&& read) {
  try {
    read();
  } catch (const Error&) {
  }
}

// The cache entry and the checkpoint are binary containers
// (host/core/binary_container.hpp): in every format version, a 40-byte
// preamble whose last 8 bytes are the checksum of everything after it
// (container_checksum of the version at offset 8). A copy of `bytes` with
// that checksum recomputed lets the fuzzer reach the header, array directory
// and payload checks; empty when `bytes` is shorter than the preamble.
inline std::string with_fnv1a_preamble_checksum(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kVersionOffset = 8, kChecksumOffset = 32;
  if (size < kContainerPreambleBytes) return {};
  std::string bytes(reinterpret_cast<const char*>(data), size);
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + kVersionOffset, sizeof(version));
  const std::uint64_t hash =
      container_checksum(version, bytes.data() + kContainerPreambleBytes, size - kContainerPreambleBytes);
  for (std::size_t i = 0; i < 8; ++i) bytes[kChecksumOffset + i] = static_cast<char>((hash >> (8 * i)) & 0xff);
  return bytes;
}

}  // namespace patchseg::fuzz
