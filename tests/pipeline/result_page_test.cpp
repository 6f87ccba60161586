#include "pipeline/result_page.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/core/error.hpp"
#include "host/dataset/body_part_label.hpp"
#include "host/dataset/label_file.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_primitives.hpp"
#include "host/mesh/mesh_writer.hpp"
#include "pipeline/segmentation_files.hpp"
#include "tests/support/temp_path.hpp"

using namespace patchseg;
using namespace patchseg::pipeline;
namespace fs = std::filesystem;

namespace result_page_test {

const std::string kFolder = "patchseg_result_page_test";

// Stand-ins for three.js: the page inlines whatever the folder holds; the
// second has a "</script>" the page must not let close its element.
std::string fake_three_js() {
  const fs::path dir = patchseg::testing::temp_path(kFolder, "three");
  fs::create_directories(dir / "build");
  fs::create_directories(dir / "examples" / "js" / "controls");
  std::ofstream(dir / "build" / "three.min.js") << "var THREE = {}; // three.min.js stand-in\n";
  std::ofstream(dir / "examples" / "js" / "controls" / "OrbitControls.js") << "var tag = '</script>';\n";
  return dir.string();
}

ResultPageOptions page_options() {
  ResultPageOptions options;
  options.three_js_dir = fake_three_js();
  return options;
}

// A 4 x 2 grid of 4 x 2 mesh units: 15 vertices, 16 triangles of equal area;
// the first 4 triangles are the head (a quarter of the area), the rest torso.
SegmentResult grid_result(const std::string& name) {
  SegmentResult r;
  r.name = name;
  r.path = patchseg::testing::temp_path(kFolder, name + ".ply").string();
  r.mesh = make_plane_grid(4, 2, 4.0, 2.0);
  const int nf = r.mesh.num_faces();
  r.face_labels = FaceData<int>(static_cast<std::size_t>(nf), 5);
  for (int f = 0; f < 4; ++f) r.face_labels[static_cast<std::size_t>(f)] = 1;
  r.vertex_labels = VertexData<int>(static_cast<std::size_t>(r.mesh.num_vertices()), 5);
  r.vertex_confidence = VertexData<float>(static_cast<std::size_t>(r.mesh.num_vertices()));
  for (int v = 0; v < r.mesh.num_vertices(); ++v) r.vertex_confidence[static_cast<std::size_t>(v)] = 0.5f + 0.03f * v;
  return r;
}

nlohmann::json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"patchseg-data\">";
  const std::size_t from = html.find(open);
  REQUIRE(from != std::string::npos);
  const std::size_t to = html.find("</script>", from);
  return nlohmann::json::parse(html.substr(from + open.size(), to - from - open.size()));
}

std::string unbase64(const std::string& text) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes;
  std::uint32_t word = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') break;
    word = (word << 6) | static_cast<std::uint32_t>(digits.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes += static_cast<char>((word >> bits) & 255);
    }
  }
  return bytes;
}

template <typename T>
std::vector<T> array_of(const nlohmann::json& base64) {
  const std::string bytes = unbase64(base64.get<std::string>());
  REQUIRE(bytes.size() % sizeof(T) == 0);
  std::vector<T> values(bytes.size() / sizeof(T));
  std::memcpy(values.data(), bytes.data(), bytes.size());
  return values;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The files `patchseg segment` writes for `r`, at r.path.
void write_outputs(const SegmentResult& r) {
  MeshAttributes attributes;
  attributes.face_labels = r.face_labels;
  attributes.vertex_labels = r.vertex_labels;
  write_mesh(r.path, r.mesh, attributes);
  write_label_file(companion_path(r.path, ".face.txt"), r.face_labels.values());
  write_label_file(companion_path(r.path, ".vertex.txt"), r.vertex_labels.values());
  std::ofstream confidence(companion_path(r.path, ".confidence.txt"));
  confidence << std::setprecision(9);  // floats read back exactly
  for (const float c : r.vertex_confidence) confidence << c << "\n";
}

}  // namespace result_page_test

using namespace result_page_test;

TEST_CASE("result page: the mesh's arrays, in its unit frame", "[result_page]") {
  const SegmentResult r = grid_result("grid");
  const ResultPage page = build_result_page({r}, page_options());
  const nlohmann::json data = page_data(page.html);
  REQUIRE(data["meshes"].size() == 1);
  const nlohmann::json& m = data["meshes"][0];
  CHECK(m["name"] == "grid");
  CHECK(m["vertices"] == 15);
  CHECK(m["faces"] == 16);
  CHECK(m["index_bytes"] == 2);

  const auto positions = array_of<float>(m["positions"]);
  REQUIRE(positions.size() == 3 * 15);
  std::vector<int> all(15);
  for (int v = 0; v < 15; ++v) all[static_cast<std::size_t>(v)] = v;
  const UnitFrame frame = unit_frame(r.mesh.vertices, all);
  for (int v = 0; v < 15; ++v)
    for (int k = 0; k < 3; ++k)
      CHECK(positions[static_cast<std::size_t>(3 * v + k)] == Approx(frame.to_unit(r.mesh.vertex(v))[k]).margin(1e-7));
  // The 4 x 2 grid's diagonal is sqrt(20): its corner sits at (-2, -1) / sqrt(20).
  CHECK(positions[0] == Approx(-2.0 / std::sqrt(20.0)));

  const auto indices = array_of<std::uint16_t>(m["indices"]);
  REQUIRE(indices.size() == 3 * 16);
  for (int f = 0; f < 16; ++f)
    for (int k = 0; k < 3; ++k) CHECK(indices[static_cast<std::size_t>(3 * f + k)] == r.mesh.faces(f, k));
  const auto labels = array_of<std::uint8_t>(m["face_labels"]);
  CHECK(std::vector<int>(labels.begin(), labels.end()) == r.face_labels.values());
  CHECK(array_of<float>(m["confidence"]) == r.vertex_confidence.values());
  CHECK(m["score"].is_null());
  CHECK(page.meshes == 1);
  CHECK_FALSE(page.summary);
}

TEST_CASE("result page: the legend holds the parts' names, the PNG's colours and area shares", "[result_page]") {
  const nlohmann::json data = page_data(build_result_page({grid_result("grid")}, page_options()).html);
  const nlohmann::json& parts = data["parts"];
  REQUIRE(parts.size() == kNumBodyParts + 1);
  for (int l = kFirstBodyPart; l < kFirstBodyPart + kNumBodyParts; ++l) {
    const nlohmann::json& part = parts[body_part_slot(l)];
    CHECK(part["label"] == l);
    CHECK(part["name"] == body_part_name(l));
    const auto c = body_part_color(l);
    CHECK(part["color"] == nlohmann::json({c[0], c[1], c[2]}));
  }
  CHECK(parts[kNumBodyParts]["label"] == kUnlabelled);
  CHECK(parts[kNumBodyParts]["name"] == "unlabelled");

  const nlohmann::json& share = data["meshes"][0]["area_share"];
  REQUIRE(share.size() == parts.size());
  for (std::size_t i = 0; i < share.size(); ++i) {
    const int label = parts[i]["label"];
    const double expected = label == 1 ? 0.25 : label == 5 ? 0.75 : 0.0;
    CHECK(share[i].get<double>() == Approx(expected).margin(1e-12));
  }
  CHECK(data["confidence_colors"].size() == 64);
  CHECK(data["confidence_colors"][0] == nlohmann::json({68, 1, 84}));  // viridis at 0
}

TEST_CASE("result page: scripts inlined without closing their element, the title escaped", "[result_page]") {
  ResultPageOptions options = page_options();
  options.title = "a <b> & c";
  options.run = {{"model", "default.psm"}};
  const std::string html = build_result_page({grid_result("grid")}, options).html;
  CHECK(html.find("var THREE = {}; // three.min.js stand-in") != std::string::npos);
  CHECK(html.find("var tag = '<\\/script>';") != std::string::npos);
  CHECK(html.find("'</script>'") == std::string::npos);
  CHECK(html.find("<title>a &lt;b&gt; &amp; c</title>") != std::string::npos);
  CHECK(html.find("@@") == std::string::npos);
  CHECK(page_data(html)["run"] == nlohmann::json::parse(R"([["model", "default.psm"]])"));
}

TEST_CASE("result page: meshes above 65536 vertices get 32-bit indices", "[result_page]") {
  SegmentResult r = grid_result("big");
  const int nv = 70000;
  r.mesh.vertices = Positions::Zero(nv, 3);
  for (int v = 0; v < nv; ++v) r.mesh.vertices.row(v) << v % 100, v / 100, 0.0;
  r.mesh.faces.row(0) << 0, 1, nv - 1;
  r.vertex_labels = VertexData<int>(static_cast<std::size_t>(nv), 5);
  r.vertex_confidence = VertexData<float>(static_cast<std::size_t>(nv), 1.0f);
  const nlohmann::json m = page_data(build_result_page({r}, page_options()).html)["meshes"][0];
  CHECK(m["index_bytes"] == 4);
  const auto indices = array_of<std::uint32_t>(m["indices"]);
  REQUIRE(indices.size() == 3 * 16);
  CHECK(indices[2] == static_cast<std::uint32_t>(nv - 1));
}

TEST_CASE("result page: scored against ground truth beside the input, not against its own labels", "[result_page]") {
  SegmentResult r = grid_result("scored");
  const fs::path input = patchseg::testing::temp_path(kFolder, "scored_input") / "scored.obj";
  fs::create_directories(input.parent_path());
  write_mesh(input.string(), r.mesh);
  // The truth: the first 6 triangles head, so 2 of the prediction's 12 torso faces are wrong.
  std::vector<int> truth(16, 5);
  for (int f = 0; f < 6; ++f) truth[static_cast<std::size_t>(f)] = 1;
  write_label_file((input.parent_path() / "scored.txt").string(), truth);
  r.input = input.string();
  const ResultPage page = build_result_page({r}, page_options());
  REQUIRE(page.summary);
  CHECK(page.summary->mean_area_accuracy == Approx(14.0 / 16.0));
  const nlohmann::json score = page_data(page.html)["meshes"][0]["score"];
  CHECK(score["area_accuracy"].get<double>() == Approx(14.0 / 16.0));
  CHECK(score["iou"][0].get<double>() == Approx(4.0 / 6.0));  // head: 4 of the 6 true, none predicted elsewhere
  CHECK(score["truth"] == (input.parent_path() / "scored.txt").lexically_normal().string());

  // The result written beside its input: its own .face.txt is no ground truth.
  SegmentResult beside = grid_result("own");
  beside.path = (input.parent_path() / "own.ply").string();
  write_mesh((input.parent_path() / "own.obj").string(), beside.mesh);
  write_label_file(companion_path(beside.path, ".face.txt"), beside.face_labels.values());
  beside.input = (input.parent_path() / "own.obj").string();
  const ResultPage unscored = build_result_page({beside}, page_options());
  CHECK_FALSE(unscored.summary);
}

TEST_CASE("result page: a dataset's ground truth by the results' names", "[result_page]") {
  const fs::path dataset = patchseg::testing::temp_path(kFolder, "dataset");
  fs::remove_all(dataset);
  fs::create_directories(dataset / "test");
  SegmentResult r = grid_result("grid");
  write_mesh((dataset / "test" / "grid.obj").string(), r.mesh);
  write_label_file((dataset / "test" / "grid.face.txt").string(), r.face_labels.values());
  ResultPageOptions options = page_options();
  options.dataset = dataset.string();
  const ResultPage page = build_result_page({r, grid_result("other")}, options);
  REQUIRE(page.summary);
  CHECK(page.summary->num_meshes == 1);
  CHECK(page.summary->mean_area_accuracy == Approx(1.0));
  REQUIRE(page.notes.size() == 1);
  CHECK(page.notes[0].find("other: no mesh of that name") == 0);
  // No result in the dataset at all: the dataset is not the results'.
  CHECK_THROWS_AS(build_result_page({grid_result("other")}, options), InputError);
}

TEST_CASE("result page: segment outputs read back from a folder with summary.json", "[result_page]") {
  const fs::path dir = patchseg::testing::temp_path(kFolder, "results");
  fs::remove_all(dir);
  fs::create_directories(dir);
  SegmentResult r = grid_result("grid");
  r.path = (dir / "grid.ply").string();
  write_outputs(r);
  write_mesh((dir / "plain.ply").string(), r.mesh);  // no label files: not a segment output
  const fs::path input = patchseg::testing::temp_path(kFolder, "grid_input.obj");
  write_mesh(input.string(), r.mesh);
  nlohmann::json summary = {{"model", "m.psm"}, {"seconds", 2.5}};
  summary["meshes"] = nlohmann::json::array({{{"input", input.string()}, {"output", "grid.ply"}}});
  std::ofstream(dir / "summary.json") << summary;

  const SegmentResultSet set = read_segment_results({dir.string()});
  REQUIRE(set.results.size() == 1);
  const SegmentResult& back = set.results[0];
  CHECK(back.name == "grid");
  CHECK(back.input == input.string());
  CHECK(back.face_labels == r.face_labels);
  CHECK(back.vertex_labels == r.vertex_labels);
  CHECK(back.vertex_confidence == r.vertex_confidence);
  CHECK(back.mesh.faces == r.mesh.faces);
  REQUIRE(set.notes.size() == 1);
  CHECK(set.notes[0].find("plain.ply") != std::string::npos);
  CHECK(set.run == std::vector<std::pair<std::string, std::string>>{{"model", "m.psm"}, {"seconds", "2.5"}});

  const fs::path out = dir / "page.html";
  const ResultPage page = write_result_page(out.string(), set.results, page_options());
  CHECK(read_text(out) == page.html);

  // A label file of the wrong length names itself.
  write_label_file(companion_path(r.path, ".vertex.txt"), {1, 2, 3});
  CHECK_THROWS_WITH(read_segment_results({r.path}), Catch::Contains("grid.vertex.txt: 3 labels, but the mesh has 15"));
  CHECK_THROWS_WITH(read_segment_results({(dir / "nothing").string()}), Catch::Contains("no such file or folder"));
}

TEST_CASE("result page: three.js missing is named", "[result_page]") {
  ResultPageOptions options;
  options.three_js_dir = patchseg::testing::temp_path(kFolder, "no_three").string();
  CHECK_THROWS_WITH(check_result_page_scripts(options), Catch::Contains("build/three.min.js: three.js not found"));
  CHECK_THROWS_AS(build_result_page({grid_result("grid")}, options), InputError);
}
