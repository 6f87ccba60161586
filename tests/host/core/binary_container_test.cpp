#include "host/core/binary_container.hpp"

#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/core/error.hpp"
#include "host/core/fnv1a.hpp"
#include "tests/support/temp_path.hpp"

using namespace patchseg;
using nlohmann::json;

namespace {

std::string temp_file(const std::string& name) {
  return testing::temp_path("patchseg_binary_container_test", name).string();
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <typename T>
T field(const std::string& bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

template <typename T>
void set_field(std::string& bytes, std::size_t offset, T value) {
  std::memcpy(bytes.data() + offset, &value, sizeof(T));
}

// A kind of file for the tests: its own magic, version 3, version 1 refused.
ContainerFormat test_format() { return {{'P', 'S', 'G', 'T', 'E', 'S', 'T', '\0'}, "test file", 3, {}}; }

// The same kind with a version-1 reader: its header's "layout" lists
// [name, type, count, offset] per array.
ContainerFormat test_format_with_version1() {
  ContainerFormat format = test_format();
  format.version1_arrays = [](const json& header, std::uint64_t) {
    std::vector<ContainerArray> arrays;
    for (const json& a : header.at("layout")) {
      arrays.push_back({a.at(0).get<std::string>(),
                        a.at(1).get<std::string>() == "int32" ? ContainerElement::kInt32 : ContainerElement::kFloat32,
                        a.at(2).get<std::uint64_t>(), a.at(3).get<std::uint64_t>()});
    }
    return arrays;
  };
  return format;
}

const std::vector<float> kFloats = {0.5f, -1.25f, 3.0f, 1e-30f, 7.0f};  // 5: not a multiple of 64 bytes
const std::vector<std::int32_t> kInts = {-1, 0, 2147483647, -2147483647 - 1, 42, 9, 11};

// A file with a float, an empty and an int array, in the test format.
std::string write_sample(const std::string& name) {
  BinaryContainerWriter writer(json{{"kind", "sample"}, {"numbers", {1, 2, 3}}});
  writer.add_array("floats", kFloats.data(), kFloats.size());
  writer.add_array("empty", static_cast<const float*>(nullptr), 0);
  writer.add_array("ints", kInts.data(), kInts.size());
  const std::string path = temp_file(name);
  writer.write(path, test_format());
  return path;
}

// `bytes` with its checksum recomputed for the version it states.
std::string sealed(std::string bytes) {
  set_field<std::uint64_t>(bytes, 32,
                           container_checksum(field<std::uint32_t>(bytes, 8), bytes.data() + 40, bytes.size() - 40));
  return bytes;
}

// `bytes` with its header replaced by `header` (padded to keep the payload
// aligned) and the sizes and checksum updated: only the header's content is wrong.
std::string with_header(const std::string& bytes, const json& header) {
  const auto header_bytes = field<std::uint64_t>(bytes, 16);
  std::string text = header.dump();
  text.append((64 - (40 + text.size()) % 64) % 64, ' ');
  std::string b = bytes.substr(0, 40) + text + bytes.substr(40 + header_bytes);
  set_field<std::uint64_t>(b, 16, text.size());
  return sealed(b);
}

json header_of(const std::string& bytes) { return json::parse(bytes.substr(40, field<std::uint64_t>(bytes, 16))); }

void expect_refused(const std::string& name, const std::string& bytes, const std::string& fragment,
                    const ContainerFormat& format = test_format()) {
  const std::string path = temp_file(name);
  write_bytes(path, bytes);
  INFO(name);
  CHECK_THROWS_AS(BinaryContainer::read(path, format), InputError);
  CHECK_THROWS_WITH(BinaryContainer::read(path, format), Catch::Contains(path) && Catch::Contains(fragment));
}

}  // namespace

TEST_CASE("a container round-trips its header and arrays", "[core][binary_container]") {
  const std::string path = write_sample("round_trip.bin");
  const BinaryContainer c = BinaryContainer::read(path, test_format());
  CHECK(c.path() == path);
  CHECK(c.version() == 3);
  CHECK(c.header() == json({{"kind", "sample"}, {"numbers", {1, 2, 3}}}));  // "arrays" removed
  REQUIRE(c.arrays().size() == 3);
  CHECK(c.float_array("floats") == kFloats);
  CHECK(c.float_array("empty").empty());
  CHECK(c.int32_array("ints") == kInts);
  REQUIRE(c.find("ints") != nullptr);
  CHECK(c.find("ints")->type == ContainerElement::kInt32);
  CHECK(c.find("ints")->count == kInts.size());
  CHECK(c.find("missing") == nullptr);
  CHECK_THROWS_WITH(c.float_array("missing"), Catch::Contains(path) && Catch::Contains("no array missing"));
  CHECK_THROWS_WITH(c.float_array("ints"), Catch::Contains(path) && Catch::Contains("int32 values, not float32"));
}

TEST_CASE("a container without arrays round-trips", "[core][binary_container]") {
  const std::string path = temp_file("no_arrays.bin");
  BinaryContainerWriter(json::object()).write(path, test_format());
  const BinaryContainer c = BinaryContainer::read(path, test_format());
  CHECK(c.header() == json::object());
  CHECK(c.arrays().empty());
}

TEST_CASE("the writer refuses a header it would clobber and repeated array names", "[core][binary_container]") {
  CHECK_THROWS_AS(BinaryContainerWriter(json::array()), Error);
  CHECK_THROWS_AS(BinaryContainerWriter(json{{"arrays", 1}}), Error);
  BinaryContainerWriter writer(json::object());
  writer.add_array("a", kFloats.data(), kFloats.size());
  CHECK_THROWS_AS(writer.add_array("a", kInts.data(), kInts.size()), Error);
  ContainerFormat legacy = test_format();
  legacy.version = 1;  // the legacy layout is read, never written
  CHECK_THROWS_AS(writer.write(temp_file("legacy.bin"), legacy), Error);
}

TEST_CASE("the container layout: preamble, padded header, 64-byte aligned arrays", "[core][binary_container]") {
  const std::string bytes = read_bytes(write_sample("layout.bin"));
  REQUIRE(bytes.size() > 40);
  CHECK(bytes.substr(0, 8) == std::string("PSGTEST\0", 8));
  CHECK(field<std::uint32_t>(bytes, 8) == 3);   // version
  CHECK(field<std::uint32_t>(bytes, 12) == 0);  // flags
  const auto header_bytes = field<std::uint64_t>(bytes, 16);
  const auto payload_bytes = field<std::uint64_t>(bytes, 24);
  CHECK(40 + header_bytes + payload_bytes == bytes.size());
  CHECK(field<std::uint64_t>(bytes, 32) == fnv1a64_words(bytes.data() + 40, header_bytes + payload_bytes));
  CHECK(bytes[40] == '{');
  const std::size_t payload_start = 40 + header_bytes;
  CHECK(payload_start % kContainerAlignment == 0);

  const json directory = header_of(bytes).at("arrays");
  REQUIRE(directory.size() == 3);
  std::uint64_t end = 0;
  for (const json& a : directory) {
    const auto offset = a.at("offset").get<std::uint64_t>();
    INFO(a.dump());
    CHECK(offset % kContainerAlignment == 0);
    CHECK(offset >= end);                                                               // in order, never overlapping
    CHECK(offset - end < kContainerAlignment);                                          // no more padding than needed
    for (std::uint64_t i = end; i < offset; ++i) CHECK(bytes[payload_start + i] == 0);  // zero padding
    end = offset + a.at("count").get<std::uint64_t>() * 4;
  }
  CHECK(end == payload_bytes);
  CHECK(directory[0] == json({{"name", "floats"}, {"type", "float32"}, {"count", 5}, {"offset", 0}}));
  CHECK(directory[1] == json({{"name", "empty"}, {"type", "float32"}, {"count", 0}, {"offset", 64}}));
  CHECK(directory[2] == json({{"name", "ints"}, {"type", "int32"}, {"count", 7}, {"offset", 64}}));
  // The values lie at their offsets, as in memory.
  CHECK(std::memcmp(bytes.data() + payload_start + 64, kInts.data(), kInts.size() * 4) == 0);
}

TEST_CASE("the checksums: byte-wise FNV-1a 64 for version 1, word-wise after", "[core][binary_container]") {
  // FNV-1a 64 of "a" (a published test vector); word-wise, a tail shorter
  // than a word is hashed byte by byte, so the two agree below 8 bytes.
  CHECK(fnv1a64("a", 1) == 0xaf63dc4c8601ec8cull);
  CHECK(fnv1a64_words("a", 1) == 0xaf63dc4c8601ec8cull);
  CHECK(container_checksum(1, "a", 1) == 0xaf63dc4c8601ec8cull);
  // One word: (offset basis ^ word) * prime, mod 2^64.
  const std::uint64_t word = 0x0807060504030201ull;
  const unsigned char bytes[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  CHECK(fnv1a64_words(bytes, 8) == (kFnv1aOffsetBasis ^ word) * 1099511628211ull);
  CHECK(fnv1a64_words(bytes, 9) == fnv1a64(bytes + 8, 1, (kFnv1aOffsetBasis ^ word) * 1099511628211ull));
  CHECK(container_checksum(2, bytes, 9) == fnv1a64_words(bytes, 9));
  CHECK(container_checksum(2, bytes, 9) != container_checksum(1, bytes, 9));
  // Any one flipped bit changes it.
  const std::string text = "a header and a payload, 40 bytes long...";
  for (std::size_t i = 0; i < text.size() * 8; ++i) {
    std::string t = text;
    t[i / 8] = static_cast<char>(t[i / 8] ^ (1 << (i % 8)));
    CHECK(fnv1a64_words(t.data(), t.size()) != fnv1a64_words(text.data(), text.size()));
  }
}

TEST_CASE("damaged containers fail naming the file and the problem", "[core][binary_container]") {
  const std::string good = read_bytes(write_sample("good.bin"));
  const auto header_bytes = field<std::uint64_t>(good, 16);

  SECTION("missing file") {
    const std::string path = temp_file("missing.bin");
    std::filesystem::remove(path);
    CHECK_THROWS_WITH(BinaryContainer::read(path, test_format()),
                      Catch::Contains(path) && Catch::Contains("cannot open the test file"));
  }
  SECTION("bad magic") {
    std::string b = good;
    b[3] = 'X';
    expect_refused("bad_magic.bin", b, "not a PatchSeg test file (bad magic)");
    expect_refused("text.bin", "a text file long enough to hold a container preamble", "bad magic");
    expect_refused("short_prefix.bin", "PSG", "truncated test file: 3 bytes");  // the magic's start, then the end
  }
  SECTION("other versions") {
    for (const std::uint32_t version : {0u, 1u, 4u, 99u}) {
      std::string b = good;
      set_field<std::uint32_t>(b, 8, version);
      expect_refused("version_" + std::to_string(version) + ".bin", b,
                     "test file format version " + std::to_string(version) +
                         " is not supported (this build reads versions 2 to 3)");
    }
  }
  SECTION("flags") {
    std::string b = good;
    set_field<std::uint32_t>(b, 12, 1);
    expect_refused("flags.bin", b, "unsupported test file flags 0x1");
  }
  SECTION("truncated in the preamble, the header and the payload") {
    for (const std::size_t size : {std::size_t{0}, std::size_t{5}, std::size_t{39}}) {
      expect_refused("truncated_" + std::to_string(size) + ".bin", good.substr(0, size),
                     "truncated test file: " + std::to_string(size) + " bytes, shorter than the 40-byte preamble");
    }
    for (const std::size_t size : {std::size_t{40}, std::size_t{40 + header_bytes / 2}, good.size() - 1}) {
      expect_refused("truncated_" + std::to_string(size) + ".bin", good.substr(0, size),
                     "truncated test file: the preamble announces");
    }
  }
  SECTION("trailing bytes") {
    expect_refused("trailing.bin", good + "xyz", "test file has 3 unexpected trailing bytes");
  }
  SECTION("absurd sizes") {
    std::string b = good;
    set_field<std::uint64_t>(b, 16, std::numeric_limits<std::uint64_t>::max());
    expect_refused("huge_header.bin", b, "truncated test file");
    b = good;
    set_field<std::uint64_t>(b, 24, std::numeric_limits<std::uint64_t>::max() - 10);
    expect_refused("huge_payload.bin", b, "truncated test file");
  }
  SECTION("a flipped byte in the header, the padding and an array") {
    for (const std::size_t at : {std::size_t{45}, std::size_t{40 + header_bytes + 30}, good.size() - 2}) {
      std::string b = good;
      b[at] ^= 0x20;
      expect_refused("flipped_" + std::to_string(at) + ".bin", b, "test file checksum mismatch (stored 0x");
    }
  }
  SECTION("a header that is not a JSON object") {
    std::string b = good;
    b[40] = '[';
    expect_refused("not_json.bin", sealed(b), "malformed test file header");
    expect_refused("json_list.bin", with_header(good, json::array({1, 2})), "the header is not a JSON object");
  }
  SECTION("a malformed array directory") {
    json h = header_of(good);
    h.erase("arrays");
    expect_refused("no_directory.bin", with_header(good, h), "malformed test file header");
    h = header_of(good);
    h["arrays"][0]["type"] = "float64";
    expect_refused("unknown_type.bin", with_header(good, h), "unknown element type \"float64\"");
    h = header_of(good);
    h["arrays"][0]["count"] = -1;
    expect_refused("negative_count.bin", with_header(good, h), "\"count\" is not an integer in the range");
    h = header_of(good);
    h["arrays"][2]["name"] = "floats";
    expect_refused("repeated_name.bin", with_header(good, h), "array floats is listed twice");
  }
  SECTION("arrays out of bounds or misaligned") {
    json h = header_of(good);
    h["arrays"][2]["count"] = 8;  // one past the payload's end
    expect_refused("one_past.bin", with_header(good, h),
                   "array ints (8 int32 values at payload offset 64) lies "
                   "outside the 92-byte payload");
    h = header_of(good);
    h["arrays"][2]["count"] = std::uint64_t{1} << 62;  // count x 4 wraps around 2^64
    expect_refused("wrapping_count.bin", with_header(good, h), "lies outside the 92-byte payload");
    h = header_of(good);
    h["arrays"][2]["offset"] = std::numeric_limits<std::uint64_t>::max() - 63;
    expect_refused("huge_offset.bin", with_header(good, h), "lies outside the 92-byte payload");
    h = header_of(good);
    h["arrays"][2]["offset"] = 4;
    expect_refused("misaligned.bin", with_header(good, h), "is not aligned to 64 bytes");
  }
  SECTION("a header whose length leaves the payload unaligned") {
    const json h = header_of(good);
    std::string text = h.dump() + " ";
    if ((40 + text.size()) % 64 == 0) text += " ";
    std::string b = good.substr(0, 40) + text + good.substr(40 + header_bytes);
    set_field<std::uint64_t>(b, 16, text.size());
    expect_refused("unaligned_payload.bin", sealed(b), "the payload does not start on a 64-byte boundary");
  }
}

TEST_CASE("version-1 files are read through the kind's directory", "[core][binary_container]") {
  // The legacy layout: the same preamble, then the header and the arrays back to back.
  const auto version1_file = [](const json& header, const std::string& payload) {
    const std::string text = header.dump();
    std::string b(40, '\0');
    std::memcpy(b.data(), "PSGTEST\0", 8);
    set_field<std::uint32_t>(b, 8, 1);
    set_field<std::uint64_t>(b, 16, text.size());
    set_field<std::uint64_t>(b, 24, payload.size());
    return sealed(b + text + payload);
  };
  const std::string payload(reinterpret_cast<const char*>(kFloats.data()), kFloats.size() * 4);
  const std::string ints(reinterpret_cast<const char*>(kInts.data()), kInts.size() * 4);
  const json header = {{"layout", {{"floats", "float32", 5, 0}, {"ints", "int32", 7, 20}}}};
  const std::string file = version1_file(header, payload + ints);

  const std::string path = temp_file("version1.bin");
  write_bytes(path, file);
  const BinaryContainer c = BinaryContainer::read(path, test_format_with_version1());
  CHECK(c.version() == 1);
  CHECK(c.header() == header);
  CHECK(c.float_array("floats") == kFloats);
  CHECK(c.int32_array("ints") == kInts);  // at offset 20: no alignment in version 1

  // Refused by a kind without a version-1 reader; its checks apply as to any file.
  expect_refused("version1_refused.bin", file, "format version 1 is not supported (this build reads versions 2 to 3)");
  expect_refused("version1_flipped.bin", file.substr(0, file.size() - 1) + "x", "checksum mismatch",
                 test_format_with_version1());
  const json outside = {{"layout", {{"floats", "float32", 5, 0}, {"ints", "int32", 8, 20}}}};
  expect_refused("version1_outside.bin", version1_file(outside, payload + ints), "array ints (8 int32 values",
                 test_format_with_version1());
  const json misaligned = {{"layout", {{"ints", "int32", 1, 2}}}};
  expect_refused("version1_misaligned.bin", version1_file(misaligned, payload), "is not aligned to 4 bytes",
                 test_format_with_version1());
  const json malformed = {{"layout", 7}};
  expect_refused("version1_malformed.bin", version1_file(malformed, payload), "malformed test file header",
                 test_format_with_version1());
}
