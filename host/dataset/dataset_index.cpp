#include "host/dataset/dataset_index.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"
#include "host/mesh/mesh_reader.hpp"

namespace patchseg {
namespace {

namespace fs = std::filesystem;

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// Regular files below `dir` (recursive or not), sorted by path.
std::vector<fs::path> list_files(const fs::path& dir, bool recursive) {
  std::vector<fs::path> files;
  if (!is_dir(dir)) return files;
  if (recursive) {
    for (const auto& item : fs::recursive_directory_iterator(dir))
      if (item.is_regular_file()) files.push_back(item.path());
  } else {
    for (const auto& item : fs::directory_iterator(dir))
      if (item.is_regular_file()) files.push_back(item.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<fs::path> list_meshes(const fs::path& dir, bool recursive) {
  std::vector<fs::path> meshes;
  for (auto& file : list_files(dir, recursive))
    if (is_mesh_file(file.string())) meshes.push_back(std::move(file));
  return meshes;
}

bool has_extension(const fs::path& dir, const std::string& ext) {
  for (const auto& file : list_files(dir, false))
    if (file.extension() == ext) return true;
  return false;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// "a/b/c.off" -> "a__b__c".
std::string entry_name(const fs::path& relative) {
  std::string name;
  for (const auto& part : relative.parent_path()) {
    if (part.empty() || part == ".") continue;
    name += part.string() + "__";
  }
  return name + relative.stem().string();
}

std::vector<std::string> folders_of(const fs::path& relative) {
  std::vector<std::string> folders;
  for (const auto& part : relative.parent_path())
    if (!part.empty() && part != ".") folders.push_back(part.string());
  return folders;
}

void add_missing(DatasetIndex& index, const fs::path& path, const std::string& what) {
  index.problems.push_back({path.string(), what});
}

// MeshCNN names a training mesh after its path in the original release:
// "MIT_animation__...", "faust__...", "scape__...", "adobe__...", "shrec__...".
std::string meshcnn_subset(const std::string& stem, Split split) {
  const auto cut = stem.find("__");
  if (cut == std::string::npos || cut == 0) return to_string(split);
  const std::string prefix = lower(stem.substr(0, cut));
  if (prefix == "mit_animation") return "mit";
  return prefix;
}

void index_meshcnn(const fs::path& root, DatasetIndex& index) {
  const fs::path seg = root / "seg";
  const fs::path sseg = root / "sseg";
  if (!is_dir(seg)) throw InputError(root.string(), "MeshCNN layout needs a seg/ folder");
  if (!is_dir(root / "train") && !is_dir(root / "test"))
    throw InputError(root.string(), "MeshCNN layout needs a train/ or test/ folder");
  std::set<std::string> stems;
  for (Split split : {Split::kTrain, Split::kTest}) {
    for (const auto& mesh : list_meshes(root / to_string(split), false)) {
      const std::string stem = mesh.stem().string();
      stems.insert(stem);
      const fs::path hard = seg / (stem + ".eseg");
      const fs::path soft = sseg / (stem + ".seseg");
      if (!is_file(hard)) {
        add_missing(index, hard, "missing edge label file for " + mesh.string());
        continue;
      }
      DatasetEntry entry;
      entry.name = stem;
      entry.mesh_path = mesh.string();
      entry.split = split;
      entry.subset = meshcnn_subset(stem, split);
      entry.labels.kind = LabelKind::kEdge;
      entry.labels.path = hard.string();
      if (is_file(soft))
        entry.labels.soft_path = soft.string();
      else
        add_missing(index, soft, "missing soft edge label file for " + mesh.string());
      index.entries.push_back(std::move(entry));
    }
  }
  for (const auto& [dir, ext] : {std::pair{seg, ".eseg"}, std::pair{sseg, ".seseg"}})
    for (const auto& file : list_files(dir, false))
      if (file.extension() == ext && !stems.count(file.stem().string()))
        add_missing(index, file, "label file without a mesh in train/ or test/");
}

// The label file of a mesh of Maron et al.'s release, and its subset.
struct MaronLabels {
  std::string subset;
  fs::path path;
  bool shared = false;
};

MaronLabels maron_labels(const fs::path& segs, Split split, const std::vector<std::string>& folders,
                         const std::string& stem) {
  const std::string first = folders.empty() ? std::string() : folders.front();
  const std::string key = lower(first);
  if (split == Split::kTrain) {
    if (key == "faust" || key == "scape") return {key, segs / key / (key + "_corrected.txt"), true};
    if (key == "mit_animation") {
      std::string pose = folders.size() > 1 ? folders[1] : std::string();
      if (pose.rfind("meshes_", 0) == 0) pose = pose.substr(7);
      return {"mit", segs / "mit" / ("mit_" + pose + "_corrected.txt"), true};
    }
  } else if (key == "shrec") {
    std::size_t digits = 0;
    while (digits < stem.size() && std::isdigit(static_cast<unsigned char>(stem[digits]))) ++digits;
    const std::string number = digits > 0 ? stem.substr(0, digits) : stem;
    return {"shrec", segs / "shrec" / ("shrec_" + number + "_full.txt"), false};
  }
  if (first.empty()) return {to_string(split), segs / (stem + ".txt"), false};
  return {key, segs / first / (stem + ".txt"), false};
}

void index_maron(const fs::path& root, DatasetIndex& index) {
  if (!is_dir(root / "meshes") || !is_dir(root / "segs"))
    throw InputError(root.string(), "Maron et al. layout needs meshes/ and segs/ folders");
  std::set<fs::path> used;
  std::set<fs::path> reported;
  for (Split split : {Split::kTrain, Split::kTest}) {
    const fs::path base = root / "meshes" / to_string(split);
    const fs::path segs = root / "segs" / to_string(split);
    for (const auto& mesh : list_meshes(base, true)) {
      const fs::path relative = fs::relative(mesh, base);
      const MaronLabels labels = maron_labels(segs, split, folders_of(relative), mesh.stem().string());
      used.insert(labels.path);
      if (!is_file(labels.path)) {
        // A shared file missing is named once, with the first mesh that needs it.
        if (reported.insert(labels.path).second)
          add_missing(index, labels.path, "missing face label file for " + mesh.string());
        continue;
      }
      DatasetEntry entry;
      entry.name = entry_name(relative);
      entry.mesh_path = mesh.string();
      entry.split = split;
      entry.subset = labels.subset;
      entry.labels.kind = LabelKind::kFace;
      entry.labels.path = labels.path.string();
      entry.labels.shared = labels.shared;
      index.entries.push_back(std::move(entry));
    }
  }
  for (const auto& file : list_files(root / "segs", true))
    if (file.extension() == ".txt" && !used.count(file)) add_missing(index, file, "label file without a mesh");
}

const std::vector<std::string>& generic_label_folders() {
  static const std::vector<std::string> kFolders = {"labels", "segs", "seg"};
  return kFolders;
}

// The first label file found for a mesh of the generic layout, searched beside
// the mesh, in <label folder>/<same sub-folders>/, then in <label folder>/.
std::optional<LabelSource> find_generic_labels(const fs::path& root, const fs::path& mesh, const fs::path& relative,
                                               LabelKind forced) {
  std::vector<fs::path> dirs = {mesh.parent_path()};
  for (const auto& folder : generic_label_folders()) {
    if (!is_dir(root / folder)) continue;
    dirs.push_back(root / folder / relative.parent_path());
    dirs.push_back(root / folder);
  }
  const std::string stem = mesh.stem().string();
  const std::vector<std::pair<std::string, LabelKind>> names = {{stem + ".face.txt", LabelKind::kFace},
                                                                {stem + ".vertex.txt", LabelKind::kVertex},
                                                                {stem + ".txt", forced},
                                                                {stem + ".seg", forced},
                                                                {stem + ".labels", forced}};
  for (const auto& dir : dirs)
    for (const auto& [name, kind] : names)
      if (is_file(dir / name)) return LabelSource{kind, (dir / name).lexically_normal().string(), "", false};
  return std::nullopt;
}

void index_generic(const fs::path& root, DatasetIndex& index, LabelKind forced) {
  const fs::path mesh_root = is_dir(root / "meshes") ? root / "meshes" : root;
  std::set<fs::path> label_dirs;
  for (const auto& folder : generic_label_folders())
    if (is_dir(root / folder)) label_dirs.insert(fs::weakly_canonical(root / folder));
  std::set<std::string> used;
  for (const auto& mesh : list_meshes(mesh_root, true)) {
    const fs::path relative = fs::relative(mesh, mesh_root);
    bool in_label_dir = false;
    for (const auto& dir : label_dirs) {
      const auto canonical = fs::weakly_canonical(mesh).string();
      if (canonical.rfind(dir.string() + "/", 0) == 0) in_label_dir = true;
    }
    if (in_label_dir) continue;
    // A folder named train or test sets the split; the folder below it, the subset.
    Split split = Split::kTest;
    fs::path below;
    bool split_seen = false;
    for (const auto& part : relative) {
      if (!split_seen && (part == "train" || part == "test")) {
        split = parse_split(part.string());
        split_seen = true;
        below.clear();
        continue;
      }
      below /= part;
    }
    const std::vector<std::string> folders = folders_of(below);
    const auto labels = find_generic_labels(root, mesh, relative, forced);
    if (!labels) {
      add_missing(index, mesh,
                  "no label file (<stem>.txt, .seg, .labels, .face.txt or .vertex.txt beside the "
                  "mesh or in labels/)");
      continue;
    }
    used.insert(labels->path);
    DatasetEntry entry;
    entry.name = entry_name(below);
    entry.mesh_path = mesh.string();
    entry.split = split;
    entry.subset = folders.empty() ? to_string(split) : folders.front();
    entry.labels = *labels;
    index.entries.push_back(std::move(entry));
  }
  for (const auto& folder : generic_label_folders())
    for (const auto& file : list_files(root / folder, true)) {
      const std::string ext = file.extension().string();
      if ((ext == ".txt" || ext == ".seg" || ext == ".labels") && !used.count(file.lexically_normal().string()))
        add_missing(index, file, "label file without a mesh");
    }
}

}  // namespace

constexpr NamedValue<DatasetLayout> kLayoutNames[] = {
    {DatasetLayout::kMeshCnn, "meshcnn"}, {DatasetLayout::kMaron, "maron"}, {DatasetLayout::kGeneric, "generic"}};
constexpr NamedValue<Split> kSplitNames[] = {{Split::kTrain, "train"}, {Split::kTest, "test"}};
constexpr NamedValue<LabelKind> kLabelKindNames[] = {
    {LabelKind::kEdge, "edge"}, {LabelKind::kFace, "face"}, {LabelKind::kVertex, "vertex"}, {LabelKind::kAuto, "auto"}};

std::string to_string(DatasetLayout layout) { return name_of(kLayoutNames, layout); }
std::string to_string(Split split) { return name_of(kSplitNames, split); }
std::string to_string(LabelKind kind) { return name_of(kLabelKindNames, kind); }

DatasetLayout parse_dataset_layout(const std::string& name) {
  return value_named(kLayoutNames, name, "dataset layout");
}
Split parse_split(const std::string& name) { return value_named(kSplitNames, name, "split"); }
LabelKind parse_label_kind(const std::string& name) { return value_named(kLabelKindNames, name, "label kind"); }

DatasetLayout detect_dataset_layout(const std::string& dir) {
  const fs::path root(dir);
  if (!is_dir(root)) throw InputError(dir, "dataset folder does not exist");
  if (has_extension(root / "seg", ".eseg") && (is_dir(root / "train") || is_dir(root / "test")))
    return DatasetLayout::kMeshCnn;
  if (is_dir(root / "meshes") && is_dir(root / "segs")) return DatasetLayout::kMaron;
  if (!list_meshes(root, true).empty()) return DatasetLayout::kGeneric;
  throw InputError(dir,
                   "no dataset found: neither seg/*.eseg with train/ or test/ (MeshCNN), "
                   "nor meshes/ and segs/ (Maron et al.), nor any mesh file");
}

DatasetIndex index_dataset(const std::string& dir, const DatasetIndexOptions& options) {
  const fs::path root(dir);
  if (!is_dir(root)) throw InputError(dir, "dataset folder does not exist");
  DatasetIndex index;
  index.root = dir;
  index.layout = options.layout ? *options.layout : detect_dataset_layout(dir);
  switch (index.layout) {
    case DatasetLayout::kMeshCnn:
      index_meshcnn(root, index);
      break;
    case DatasetLayout::kMaron:
      index_maron(root, index);
      break;
    case DatasetLayout::kGeneric:
      index_generic(root, index, options.generic_label_kind);
      break;
  }
  std::stable_sort(index.entries.begin(), index.entries.end(), [](const DatasetEntry& a, const DatasetEntry& b) {
    return std::tie(a.split, a.subset, a.name) < std::tie(b.split, b.subset, b.name);
  });
  std::map<std::pair<Split, std::string>, std::string> seen;
  for (const auto& entry : index.entries) {
    const auto [it, inserted] = seen.try_emplace({entry.split, entry.name}, entry.mesh_path);
    if (!inserted)
      index.problems.push_back(
          {entry.mesh_path, "name '" + entry.name + "' already used by " + it->second + " in the same split"});
  }
  return index;
}

std::optional<LabelSource> find_labels_beside(const std::string& mesh_path, LabelKind forced) {
  const fs::path mesh(mesh_path);
  return find_generic_labels(mesh.parent_path(), mesh, mesh.filename(), forced);
}

std::vector<DatasetEntry> split_entries(const DatasetIndex& index, const std::string& split) {
  std::vector<DatasetEntry> entries;
  for (const DatasetEntry& entry : index.entries)
    if (split == "all" || to_string(entry.split) == split) entries.push_back(entry);
  if (entries.empty()) throw InputError(index.root, "no labelled mesh in split '" + split + "'");
  return entries;
}

}  // namespace patchseg
