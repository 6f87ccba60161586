#pragma once
// A process-wide choice among named alternatives (a GEMM backend, a
// convolution algorithm): the value set in code, else the named environment
// variable parsed by `parse`, else the default.

#include <cstdlib>
#include <optional>
#include <string>

namespace patchseg {

template <typename T>
class ProcessChoice {
 public:
  using Parser = T (*)(const std::string&);
  ProcessChoice(const char* variable, T fallback, Parser parse)
      : variable_(variable), fallback_(fallback), parse_(parse) {}

  T get() const {
    if (chosen_) return *chosen_;
    const char* env = std::getenv(variable_);
    return env != nullptr && *env != '\0' ? parse_(env) : fallback_;
  }
  void set(T value) { chosen_ = value; }

 private:
  const char* variable_;
  T fallback_;
  Parser parse_;
  std::optional<T> chosen_;
};

}  // namespace patchseg
