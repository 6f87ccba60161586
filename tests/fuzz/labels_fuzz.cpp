// Fuzzes the label files: read_label_file, read_soft_label_file, and the
// input as the labels of a small fixed mesh (an octahedron: 6 vertices,
// 8 faces, 12 edges) the way load_labeled_mesh reads them, as hard edge,
// face, vertex and auto labels and as soft edge labels.

#include <string>

#include "host/dataset/label_file.hpp"
#include "host/dataset/labeled_mesh.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

constexpr char kOctahedron[] =
    "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
    "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
constexpr char kOctahedronEdgeLabels[] = "1\n2\n3\n4\n5\n6\n7\n8\n1\n2\n3\n4\n";

struct FixedMesh {
  std::string mesh_path;
  std::string edge_labels_path;
};

const FixedMesh& fixed_mesh() {
  static const FixedMesh mesh = [] {
    using patchseg::fuzz::write_input_file;
    const auto* obj = reinterpret_cast<const std::uint8_t*>(kOctahedron);
    const auto* eseg = reinterpret_cast<const std::uint8_t*>(kOctahedronEdgeLabels);
    return FixedMesh{write_input_file("octahedron.obj", obj, sizeof(kOctahedron) - 1),
                     write_input_file("octahedron.eseg", eseg, sizeof(kOctahedronEdgeLabels) - 1)};
  }();
  return mesh;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace patchseg;
  const FixedMesh& mesh = fixed_mesh();
  const std::string path = fuzz::write_input_file("labels.txt", data, size);
  fuzz::expect_clean([&] { read_label_file(path); });
  fuzz::expect_clean([&] { read_soft_label_file(path); });
  for (const LabelKind kind : {LabelKind::kEdge, LabelKind::kFace, LabelKind::kVertex, LabelKind::kAuto}) {
    DatasetEntry entry;
    entry.name = "octahedron";
    entry.mesh_path = mesh.mesh_path;
    entry.labels.kind = kind;
    entry.labels.path = path;
    fuzz::expect_clean([&] { load_labeled_mesh(entry); });
  }
  DatasetEntry soft;
  soft.name = "octahedron";
  soft.mesh_path = mesh.mesh_path;
  soft.labels.kind = LabelKind::kEdge;
  soft.labels.path = mesh.edge_labels_path;
  soft.labels.soft_path = path;
  fuzz::expect_clean([&] { load_labeled_mesh(soft); });
  return 0;
}
