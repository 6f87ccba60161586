#include "host/core/atomic_file.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/core/error.hpp"

namespace {

namespace fs = std::filesystem;

std::string contents_of(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("an atomic write makes the missing folders of its path", "[core][atomic_file]") {
  const fs::path root = fs::temp_directory_path() / "patchseg_atomic_file_test_folders";
  fs::remove_all(root);
  const fs::path target = root / "a" / "b" / "out.txt";
  patchseg::write_file_atomically(target.string(), [](std::ostream& out) { out << "written\n"; });
  CHECK(contents_of(target) == "written\n");
  // A file where a folder must go is refused, naming the path.
  const fs::path blocked = root / "a" / "b" / "out.txt" / "inner.txt";
  CHECK_THROWS_WITH(patchseg::write_file_atomically(blocked.string(), [](std::ostream& out) { out << "x"; }),
                    Catch::Contains(blocked.string()) && Catch::Contains("cannot make the folder"));
  fs::remove_all(root);
}

TEST_CASE("a failed atomic write leaves the old file as it was", "[core][atomic_file]") {
  const fs::path root = fs::temp_directory_path() / "patchseg_atomic_file_test_failure";
  fs::remove_all(root);
  const fs::path target = root / "out.txt";
  patchseg::write_file_atomically(target.string(), [](std::ostream& out) { out << "old\n"; });
  CHECK_THROWS_AS(patchseg::write_file_atomically(target.string(),
                                                  [](std::ostream& out) {
                                                    out << "new\n";
                                                    throw patchseg::Error("interrupted");
                                                  }),
                  patchseg::Error);
  CHECK(contents_of(target) == "old\n");
  CHECK(std::distance(fs::directory_iterator(root), fs::directory_iterator()) == 1);
  fs::remove_all(root);
}
