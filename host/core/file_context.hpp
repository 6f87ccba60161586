#pragma once
// The one place where the errors of a computation on a file's content get the
// file's name: a command that processes a file runs the work through
// naming_file, so whatever the computation throws reads "PATH: problem".

#include <new>
#include <stdexcept>
#include <string>
#include <utility>

#include "host/core/error.hpp"

namespace patchseg {

// Runs work() and returns its result. A DegenerateMeshError, or memory running
// out, becomes an InputError naming `path` (the file is what the machine cannot
// process); a plain Error, a bug, keeps its type and gets the path in front;
// errors that already name a file, an option or a device pass through.
template <typename Work>
decltype(auto) naming_file(const std::string& path, Work&& work) {
  try {
    return std::forward<Work>(work)();
  } catch (const InputError&) {
    throw;
  } catch (const UsageError&) {
    throw;
  } catch (const DeviceError&) {
    throw;
  } catch (const DegenerateMeshError& e) {
    throw InputError(path, e.what());
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw InputError(path, "not enough memory to process it");
  } catch (const std::length_error&) {  // a container asked for more than it can ever hold
    throw InputError(path, "not enough memory to process it");
  }
}

}  // namespace patchseg
