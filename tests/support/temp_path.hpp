#pragma once
// A path for a test's files under the system's temporary directory, in a
// folder of the test's own (created if missing): tests that run in parallel
// processes then never share a file.

#include <filesystem>
#include <string>

namespace patchseg::testing {

inline std::filesystem::path temp_path(const std::string& folder, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::create_directories(dir);
  return dir / name;
}

}  // namespace patchseg::testing
