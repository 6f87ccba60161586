#include "host/dataset/label_file.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>

#include "host/core/error.hpp"

namespace {

namespace fs = std::filesystem;

// A file under the temporary folder holding `text`, removed at scope exit.
struct TempFile {
  fs::path path;
  explicit TempFile(const std::string& name, const std::string& text)
      : path(fs::temp_directory_path() / ("patchseg_label_file_test_" + name)) {
    std::ofstream(path) << text;
  }
  ~TempFile() { fs::remove(path); }
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const patchseg::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("read_label_file reads one label per line", "[dataset][label_file]") {
  TempFile file("ok.txt", "1\n 8 \r\n5\n\n\n");
  CHECK(patchseg::read_label_file(file.path.string()) == std::vector<int>{1, 8, 5});
}

TEST_CASE("read_label_file names the file and line of each defect", "[dataset][label_file]") {
  using Catch::Matchers::Contains;
  TempFile zero("zero.txt", "1\n0\n");
  TempFile nine("nine.txt", "1\n2\n9\n");
  TempFile word("word.txt", "head\n");
  TempFile fraction("fraction.txt", "1\n2.5\n");
  TempFile gap("gap.txt", "1\n\n2\n");
  const auto read = [](const TempFile& f) { return error_of([&] { patchseg::read_label_file(f.path.string()); }); };
  CHECK_THAT(read(zero), Contains(zero.path.string()) && Contains("line 2") && Contains("label 0 outside 1..8"));
  CHECK_THAT(read(nine), Contains("line 3") && Contains("label 9 outside 1..8"));
  CHECK_THAT(read(word), Contains("line 1") && Contains("'head' is not an integer"));
  CHECK_THAT(read(fraction), Contains("line 2") && Contains("'2.5' is not an integer"));
  CHECK_THAT(read(gap), Contains("line 2") && Contains("blank line"));
  CHECK_THAT(error_of([] { patchseg::read_label_file("/nonexistent/labels.txt"); }),
             Contains("/nonexistent/labels.txt") && Contains("cannot open"));
}

TEST_CASE("read_label_file reads 0 (unlabelled) only when asked to", "[dataset][label_file]") {
  using Catch::Matchers::Contains;
  TempFile debris("debris.txt", "3\n0\n8\n");
  CHECK(patchseg::read_label_file(debris.path.string(), true) == std::vector<int>{3, 0, 8});
  CHECK_THAT(error_of([&] { patchseg::read_label_file(debris.path.string()); }), Contains("label 0 outside 1..8"));
  TempFile negative("negative.txt", "3\n-1\n");
  CHECK_THAT(error_of([&] { patchseg::read_label_file(negative.path.string(), true); }),
             Contains("line 2") && Contains("label -1 outside 0..8"));
}

TEST_CASE("read_soft_label_file reads eight scores per line", "[dataset][label_file]") {
  using Catch::Matchers::Contains;
  TempFile ok("soft.seseg", "0.5 0 0 0 0 0 0 0\n0 0 0 0 0.25 0.25 0 0\n");
  const auto scores = patchseg::read_soft_label_file(ok.path.string());
  REQUIRE(scores.size() == 2);
  CHECK(scores[0][0] == 0.5);
  CHECK(scores[1][4] == 0.25);
  CHECK(scores[1][5] == 0.25);
  TempFile short_line("short.seseg", "0.5 0 0 0 0 0 0 0\n0 0 0\n");
  TempFile negative("negative.seseg", "0.5 0 0 0 0 0 0 -1\n");
  TempFile long_line("long.seseg", "0 0 0 0 0 0 0 0 0\n");
  CHECK_THAT(error_of([&] { patchseg::read_soft_label_file(short_line.path.string()); }),
             Contains("line 2") && Contains("expected 8 scores"));
  CHECK_THAT(error_of([&] { patchseg::read_soft_label_file(negative.path.string()); }), Contains("negative score"));
  CHECK_THAT(error_of([&] { patchseg::read_soft_label_file(long_line.path.string()); }), Contains("expected 8 scores"));
}

TEST_CASE("write_label_file round-trips", "[dataset][label_file]") {
  const fs::path path = fs::temp_directory_path() / "patchseg_label_file_test_roundtrip.txt";
  const std::vector<int> labels = {3, 1, 4, 1, 5, 8, 2, 6};
  patchseg::write_label_file(path.string(), labels);
  CHECK(patchseg::read_label_file(path.string()) == labels);
  fs::remove(path);
}

TEST_CASE("body part names follow the benchmark's table", "[dataset][label_file]") {
  CHECK(patchseg::body_part_name(1) == "head");
  CHECK(patchseg::body_part_name(5) == "torso");
  CHECK(patchseg::body_part_name(8) == "foot");
  CHECK_THROWS_AS(patchseg::body_part_name(0), patchseg::Error);
  CHECK_THROWS_AS(patchseg::body_part_name(9), patchseg::Error);
}
