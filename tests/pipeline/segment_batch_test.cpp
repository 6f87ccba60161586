// Which files a batch segments and where each one's outputs go: files by
// their stem, folders searched below by their path inside, coinciding names
// told apart by the source's extension, and inputs that cannot be used
// refused before any work.
#include "pipeline/segment_batch.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "host/core/error.hpp"

namespace {

namespace fs = std::filesystem;

// A fresh folder, removed at scope exit.
struct BatchFolder {
  fs::path path;
  explicit BatchFolder(const std::string& name) : path(fs::temp_directory_path() / ("patchseg_segment_batch_" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~BatchFolder() { fs::remove_all(path); }
  std::string touch(const std::string& name) const {
    fs::create_directories((path / name).parent_path());
    std::ofstream(path / name) << "v 0 0 0\n";
    return (path / name).string();
  }
};

}  // namespace

TEST_CASE("a batch's outputs: files by stem, folders by their path inside", "[pipeline][segment_batch]") {
  const BatchFolder in("outputs");
  const std::string single = in.touch("alone/scan.OBJ");
  in.touch("scans/b.stl");
  in.touch("scans/deep/c.off");
  in.touch("scans/notes.txt");
  const std::string out = (in.path / "out").string();
  const auto outputs = patchseg::pipeline::batch_outputs({single, (in.path / "scans").string()}, out);
  REQUIRE(outputs.size() == 3);
  CHECK(outputs[0] == std::pair{single, out + "/scan.ply"});
  CHECK(outputs[1] == std::pair{(in.path / "scans/b.stl").string(), out + "/b.ply"});
  CHECK(outputs[2] == std::pair{(in.path / "scans/deep/c.off").string(), out + "/deep/c.ply"});
}

TEST_CASE("a batch's coinciding outputs are told apart", "[pipeline][segment_batch]") {
  const BatchFolder in("coinciding");
  const std::string obj = in.touch("a.obj"), ply = in.touch("a.ply");
  const std::string out = (in.path / "out").string();
  const auto outputs = patchseg::pipeline::batch_outputs({obj, ply, obj}, out);
  REQUIRE(outputs.size() == 3);
  CHECK(outputs[0].second == out + "/a_obj.ply");
  CHECK(outputs[1].second == out + "/a_ply.ply");
  CHECK(outputs[2].second == out + "/a_obj_2.ply");
}

TEST_CASE("a batch refuses inputs it cannot use, naming them", "[pipeline][segment_batch]") {
  const BatchFolder in("refused");
  const std::string out = (in.path / "out").string();
  const std::string missing = (in.path / "missing.obj").string();
  CHECK_THROWS_WITH(patchseg::pipeline::batch_outputs({missing}, out),
                    Catch::Contains(missing) && Catch::Contains("no such file or folder"));
  const std::string notes = in.touch("empty/notes.txt");
  CHECK_THROWS_WITH(patchseg::pipeline::batch_outputs({(in.path / "empty").string()}, out),
                    Catch::Contains("holds no mesh file"));
  CHECK_THROWS_WITH(patchseg::pipeline::batch_outputs({notes}, out), Catch::Contains("not a mesh file"));
  CHECK_THROWS_AS(patchseg::pipeline::check_model_files({missing}), patchseg::InputError);
}
