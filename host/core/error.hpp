#pragma once
// The library's error policy: throw a patchseg::Error (or a subclass) whose
// message carries the context a user needs (file, line, element index), in
// plain words. Tools catch at main and map the type to an exit code (a plain
// Error is a broken invariant, a bug); library code never exits.

#include <stdexcept>
#include <string>

namespace patchseg {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A command-line option or environment variable whose value cannot be used
// (a vertex index past the mesh's end, an unknown feature letter).
class UsageError : public Error {
 public:
  using Error::Error;
};

// A file that cannot be read or whose content is malformed. The message starts
// with the file's path.
class InputError : public Error {
 public:
  InputError(const std::string& path, const std::string& problem) : Error(path + ": " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A well-formed mesh whose geometry defeats a computation (too few distinct
// eigenvalues for a spectrum, a patch of zero area). The computation does not
// know the mesh's file; the command that read it rethrows this as an
// InputError naming the file (host/core/file_context.hpp).
class DegenerateMeshError : public Error {
 public:
  using Error::Error;
};

// An OpenCL device, driver or kernel problem.
class DeviceError : public Error {
 public:
  using Error::Error;
};

}  // namespace patchseg
