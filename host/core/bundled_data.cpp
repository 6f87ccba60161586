#include "host/core/bundled_data.hpp"

#include <system_error>

#include "host/core/error.hpp"

namespace patchseg {

std::filesystem::path executable_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find the running program's file (/proc/self/exe): " + ec.message());
  return self;
}

std::filesystem::path bundled_data_path(const std::filesystem::path& relative,
                                        const std::filesystem::path& executable) {
  return (executable.parent_path() / ".." / "share" / "patchseg" / relative).lexically_normal();
}

std::filesystem::path find_bundled_data(const std::filesystem::path& relative) {
  const std::filesystem::path path = bundled_data_path(relative, executable_path());
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path.string(), "bundled file not found (looked for share/patchseg/" + relative.string() +
                                        " beside the executable's folder)");
  }
  return path;
}

}  // namespace patchseg
