#pragma once
// The library's error policy: throw a patchseg::Error (or a subclass) whose
// message carries the context a user needs (file, line, element index).
// Tools catch at main and map the type to an exit code; library code never exits.

#include <stdexcept>
#include <string>

namespace patchseg {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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

// An OpenCL device, driver or kernel problem.
class DeviceError : public Error {
 public:
  using Error::Error;
};

}  // namespace patchseg
