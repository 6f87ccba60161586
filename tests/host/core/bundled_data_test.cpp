#include "host/core/bundled_data.hpp"

#include <catch2/catch.hpp>

#include <filesystem>

#include "host/core/error.hpp"

namespace fs = std::filesystem;

TEST_CASE("bundled data lies in share/patchseg beside the executable's folder", "[core]") {
  // The build tree and an install prefix share the layout.
  CHECK(patchseg::bundled_data_path("models/default.psm", "/work/build/tools/patchseg") ==
        fs::path("/work/build/share/patchseg/models/default.psm"));
  CHECK(patchseg::bundled_data_path("models/default.psm", "/opt/patchseg/bin/patchseg") ==
        fs::path("/opt/patchseg/share/patchseg/models/default.psm"));
  CHECK(patchseg::bundled_data_path("a.txt", "/bin/x") == fs::path("/share/patchseg/a.txt"));
}

TEST_CASE("executable_path is this test program; a missing bundled file is named", "[core]") {
  const fs::path self = patchseg::executable_path();
  CHECK(self.is_absolute());
  CHECK(fs::is_regular_file(self));
  CHECK(self.filename() == "test_core");
  const fs::path missing = "no/such/bundled_file.txt";
  try {
    patchseg::find_bundled_data(missing);
    FAIL("found a file that does not exist");
  } catch (const patchseg::InputError& e) {
    CHECK(e.path() == patchseg::bundled_data_path(missing, self).string());
  }
}
