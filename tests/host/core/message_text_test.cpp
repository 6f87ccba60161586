#include "host/core/message_text.hpp"

#include <catch2/catch.hpp>
#include <string>

#include "host/core/file_context.hpp"
#include "host/core/json_problem.hpp"

using patchseg::printable;

TEST_CASE("printable keeps plain text and escapes every other byte", "[core]") {
  CHECK(printable("end_heder") == "end_heder");
  CHECK(printable(std::string("a\x1b[2Jb", 6)) == "a\\x1B[2Jb");
  CHECK(printable(std::string("\0\xff\n", 3)) == "\\x00\\xFF\\x0A");
  CHECK(printable("C:\\mesh") == "C:\\\\mesh");
  CHECK(printable("") == "");
}

TEST_CASE("printable cuts a long quote", "[core]") {
  const std::string long_text(1000, 'x');
  CHECK(printable(long_text) == std::string(patchseg::kMaxQuotedBytes, 'x') + "...");
  CHECK(printable("abcdef", 3) == "abc...");
  CHECK(printable("abc", 3) == "abc");
}

TEST_CASE("counts agree with their nouns", "[core]") {
  CHECK(patchseg::count_of(0, "vertex", "vertices") == "0 vertices");
  CHECK(patchseg::count_of(1, "vertex", "vertices") == "1 vertex");
  CHECK(patchseg::count_of(1000, "vertex", "vertices") == "1000 vertices");
  CHECK(patchseg::count_of(1, "face", "faces") == "1 face");
  CHECK(patchseg::noun_for(2, "component", "components") == "components");
}

TEST_CASE("byte sizes read in bytes, MiB or GiB", "[core]") {
  CHECK(patchseg::byte_size_text(512) == "512 bytes");
  CHECK(patchseg::byte_size_text(3.5 * 1024 * 1024) == "3.5 MiB");
  CHECK(patchseg::byte_size_text(1.5 * 1024 * 1024 * 1024) == "1.5 GiB");
}

TEST_CASE("naming_file puts the file's name on what a computation throws", "[core]") {
  using namespace patchseg;
  CHECK(naming_file("a.obj", [] { return 7; }) == 7);
  try {
    naming_file("a.obj", []() -> int { throw DegenerateMeshError("the mesh has no area"); });
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.path() == "a.obj");
    CHECK(std::string(e.what()) == "a.obj: the mesh has no area");
  }
  CHECK_THROWS_MATCHES(naming_file("a.obj", [] { throw std::bad_alloc(); }), InputError,
                       Catch::Message("a.obj: not enough memory to process it"));
  // A bug keeps its type (exit 1) but names the file.
  try {
    naming_file("a.obj", [] { throw Error("broken invariant"); });
    FAIL("no error");
  } catch (const InputError&) {
    FAIL("a plain error became an input error");
  } catch (const Error& e) {
    CHECK(std::string(e.what()) == "a.obj: broken invariant");
  }
  // Errors that already say what is wrong pass unchanged.
  CHECK_THROWS_MATCHES(naming_file("a.obj", [] { throw InputError("b.txt", "bad"); }), InputError,
                       Catch::Message("b.txt: bad"));
  CHECK_THROWS_MATCHES(naming_file("a.obj", [] { throw UsageError("--source 9: out of range"); }), UsageError,
                       Catch::Message("--source 9: out of range"));
}

TEST_CASE("a JSON problem reads without the parser's tag and with the file's bytes escaped", "[core]") {
  try {
    const nlohmann::json parsed = nlohmann::json::parse(std::string("{\"a\": \xff}"));
    FAIL("no parse error: read " << parsed.dump());
  } catch (const nlohmann::json::exception& e) {
    const std::string problem = patchseg::json_problem(e);
    CHECK(problem.rfind("parse error", 0) == 0);
    CHECK(problem.find("[json.exception") == std::string::npos);
    // The parser quotes the byte it stopped at.
    CHECK(problem.find('\xff') == std::string::npos);
    CHECK(problem.find("\\xFF") != std::string::npos);
  }
}
