// Fuzzes dataset indexing and loading: the input is a tiny folder tree in
// text form, each file a line "=== <relative path>" followed by its content
// up to the next such line, e.g.
//
//   === train/a.obj
//   v 0 0 0
//   ...
//   === seg/a.eseg
//   1
//
// It is written to a fresh scratch folder, indexed by index_dataset (layout
// detected, then each layout forced), and every entry of the detected index
// is loaded by load_labeled_mesh. Paths that could leave the folder, and
// files past the first kMaxFiles, are skipped.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "host/dataset/dataset_index.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kFileMarker = "=== ";
constexpr int kMaxFiles = 12;
constexpr int kMaxDepth = 6;
constexpr std::size_t kMaxPathChars = 80;
constexpr std::size_t kMaxEntries = 8;

// The relative path of a file line, or nullopt when it is not a safe one.
std::optional<fs::path> safe_relative_path(std::string_view text) {
  if (text.empty() || text.size() > kMaxPathChars) return std::nullopt;
  for (const char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.' || c == '/';
    if (!ok) return std::nullopt;
  }
  fs::path relative;
  int depth = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('/', start), text.size());
    const std::string_view part = text.substr(start, end - start);
    if (part.empty() || part == "." || part == ".." || ++depth > kMaxDepth) return std::nullopt;
    relative /= std::string(part);
    start = end + 1;
  }
  return relative;
}

// Writes the files the input describes below `root`.
void write_tree(const fs::path& root, std::string_view input) {
  int files = 0;
  std::size_t at = input.starts_with(kFileMarker) ? 0 : input.find(std::string("\n") + kFileMarker.data());
  if (at != std::string_view::npos && at != 0) ++at;
  while (at != std::string_view::npos && files < kMaxFiles) {
    const std::size_t name_start = at + kFileMarker.size();
    const std::size_t name_end = std::min(input.find('\n', name_start), input.size());
    const std::size_t content_start = std::min(name_end + 1, input.size());
    std::size_t next = input.find(std::string("\n") + kFileMarker.data(), name_end);
    const std::size_t content_end = next == std::string_view::npos ? input.size() : next + 1;
    if (next != std::string_view::npos) ++next;
    if (const auto relative = safe_relative_path(input.substr(name_start, name_end - name_start))) {
      const fs::path file = root / *relative;
      std::error_code ec;
      fs::create_directories(file.parent_path(), ec);
      if (!ec && !fs::exists(file, ec)) {
        patchseg::fuzz::write_bytes(file, input.data() + content_start, content_end - content_start);
        ++files;
      }
    }
    at = next;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace patchseg;
  const fs::path root = fuzz::scratch_dir() / "dataset";
  fs::remove_all(root);
  fs::create_directories(root);
  write_tree(root, std::string_view(reinterpret_cast<const char*>(data), size));
  fuzz::expect_clean([&] {
    const DatasetIndex index = index_dataset(root.string());
    for (std::size_t i = 0; i < index.entries.size() && i < kMaxEntries; ++i)
      fuzz::expect_clean([&] { load_labeled_mesh(index.entries[i]); });
  });
  for (const DatasetLayout layout : {DatasetLayout::kMeshCnn, DatasetLayout::kMaron, DatasetLayout::kGeneric}) {
    DatasetIndexOptions options;
    options.layout = layout;
    fuzz::expect_clean([&] { index_dataset(root.string(), options); });
  }
  fs::remove_all(root);
  return 0;
}
