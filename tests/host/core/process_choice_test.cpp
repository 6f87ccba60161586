#include "host/core/process_choice.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <stdexcept>

namespace {

enum class Colour { kRed, kBlue };

Colour parse_colour(const std::string& name) {
  if (name == "red") return Colour::kRed;
  if (name == "blue") return Colour::kBlue;
  throw std::invalid_argument("unknown colour " + name);
}

constexpr const char* kVariable = "PATCHSEG_TEST_COLOUR";

}  // namespace

TEST_CASE("a process choice is the value set, else the environment's, else the default", "[core]") {
  patchseg::ProcessChoice<Colour> choice(kVariable, Colour::kRed, parse_colour);
  ::unsetenv(kVariable);
  CHECK(choice.get() == Colour::kRed);
  ::setenv(kVariable, "", 1);
  CHECK(choice.get() == Colour::kRed);  // empty: unset
  ::setenv(kVariable, "blue", 1);
  CHECK(choice.get() == Colour::kBlue);
  ::setenv(kVariable, "green", 1);
  CHECK_THROWS_AS(choice.get(), std::invalid_argument);
  choice.set(Colour::kBlue);
  CHECK(choice.get() == Colour::kBlue);  // set in code: the environment no longer counts
  choice.set(Colour::kRed);
  CHECK(choice.get() == Colour::kRed);
  ::unsetenv(kVariable);
}
