#pragma once
// Files that ship beside the executable. The build tree and an install
// prefix share one layout, so a program finds its data from its own path:
//   build/tools/patchseg        -> build/share/patchseg/<file>
//   <prefix>/bin/patchseg       -> <prefix>/share/patchseg/<file>
// i.e. <folder of the executable>/../share/patchseg/<file>. The build copies
// models/default.psm and models/default.json to share/patchseg/models/.

#include <filesystem>

namespace patchseg {

// The running program's file (/proc/self/exe, links resolved). Throws Error
// when the system does not say.
std::filesystem::path executable_path();

// <folder of `executable`>/../share/patchseg/<relative>, lexically normalised;
// whether it exists is not checked.
std::filesystem::path bundled_data_path(const std::filesystem::path& relative, const std::filesystem::path& executable);

// The bundled file `relative` (e.g. "models/default.psm") of the running
// program. Throws InputError naming the path looked at when no such file exists.
std::filesystem::path find_bundled_data(const std::filesystem::path& relative);

}  // namespace patchseg
