#include "host/cl/embedded_kernels.hpp"

#include <fstream>
#include <sstream>

#include "host/core/error.hpp"

namespace patchseg::cl {

std::string kernel_source(const std::string& name) {
#ifdef PATCHSEG_KERNEL_DIR
  const std::string path = std::string(PATCHSEG_KERNEL_DIR) + "/" + name;
  std::ifstream in(path);
  if (!in) throw Error("cannot read kernel source " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
#else
  const auto& kernels = embedded_kernels();
  const auto it = kernels.find(name);
  if (it == kernels.end()) throw Error("no embedded kernel named " + name);
  return it->second;
#endif
}

}  // namespace patchseg::cl
