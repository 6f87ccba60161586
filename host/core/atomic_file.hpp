#pragma once
// Files appear whole or not at all: content goes to a temporary file beside
// the target, which is flushed and renamed over it only when complete.

#include <functional>
#include <ostream>
#include <string>

namespace patchseg {

// Calls `write` with a stream to a temporary file next to `path` (making
// `path`'s folder first when it is missing), then renames it to `path`. On any exception (from `write` or the file
// system) the temporary is removed, `path` is left as it was, and the exception propagates (file system failures as
// InputError naming `path`). The temporary is `path`.tmp.<pid>; those of processes no longer running (killed mid-write)
// are removed first, so a killed writer leaves nothing once it is rerun.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                           bool binary = false);

}  // namespace patchseg
