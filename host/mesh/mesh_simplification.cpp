#include "host/mesh/mesh_simplification.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <vector>

#include "host/core/error.hpp"

namespace patchseg {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// A binary module that allows every collapse and records which vertex each
// removed vertex went into.
template <class MeshT>
class ModCollapseRecorderT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModCollapseRecorderT, MeshT, CollapseRecorder);

  explicit ModCollapseRecorderT(MeshT& mesh) : Base(mesh, true), collapsed_into(mesh.n_vertices(), -1) {}

  float collapse_priority(const CollapseInfo& /*collapse*/) override { return Base::LEGAL_COLLAPSE; }
  void postprocess_collapse(const CollapseInfo& collapse) override {
    collapsed_into[collapse.v0.idx()] = collapse.v1.idx();
  }

  std::vector<int> collapsed_into;  // -1 where the vertex was never removed
};

}  // namespace

MeshSimplification simplify_mesh(const TriangleMesh& mesh, int target_vertices) {
  if (target_vertices < 4) throw Error("mesh simplification: the target must be at least 4 vertices");
  OmMesh om;
  std::vector<OmMesh::VertexHandle> handles(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    handles[v] = om.add_vertex(OmMesh::Point(mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2)));
  }
  // Faces OpenMesh cannot hold (at non-manifold vertices) are left out of
  // the simplification; their vertices keep a representative all the same.
  omerr().disable();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    om.add_face(handles[mesh.faces(f, 0)], handles[mesh.faces(f, 1)], handles[mesh.faces(f, 2)]);
  }
  omerr().enable();

  OpenMesh::Decimater::DecimaterT<OmMesh> decimater(om);
  OpenMesh::Decimater::ModQuadricT<OmMesh>::Handle quadric;
  typename ModCollapseRecorderT<OmMesh>::Handle recorder;
  decimater.add(quadric);
  decimater.add(recorder);
  decimater.module(quadric).unset_max_err();
  decimater.initialize();
  decimater.decimate_to(static_cast<std::size_t>(target_vertices));
  const std::vector<int>& collapsed_into = decimater.module(recorder).collapsed_into;

  MeshSimplification out;
  std::vector<int> new_index(mesh.num_vertices(), -1);
  int kept = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!om.status(handles[v]).deleted()) new_index[v] = kept++;
  out.mesh.vertices.resize(kept, 3);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (new_index[v] >= 0) out.mesh.vertices.row(new_index[v]) = mesh.vertices.row(v);
  std::vector<int> corners;
  for (const auto face : om.faces()) {
    for (const auto vertex : om.fv_range(face)) corners.push_back(new_index[vertex.idx()]);
  }
  out.mesh.faces = Eigen::Map<const Triangles>(corners.data(), static_cast<Eigen::Index>(corners.size() / 3), 3);

  // Follow each vertex's chain of collapses to a survivor, shortening the
  // chains on the way. A long chain drifts along the surface, so the survivor
  // is then walked downhill over the simplified mesh's edges to the vertex
  // nearest the original one: near in space and reached along the surface.
  std::vector<std::vector<int>> neighbours(kept);
  for (int f = 0; f < out.mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) neighbours[out.mesh.faces(f, k)].push_back(out.mesh.faces(f, (k + 1) % 3));
  const auto nearest_downhill = [&](int start, const Eigen::Vector3d& point) {
    int at = start;
    double best = (out.mesh.vertex(at) - point).squaredNorm();
    for (bool moved = true; moved;) {
      moved = false;
      for (int next : neighbours[at]) {
        const double d = (out.mesh.vertex(next) - point).squaredNorm();
        if (d < best) {
          best = d;
          at = next;
          moved = true;
        }
      }
    }
    return at;
  };
  std::vector<int> survivor(mesh.num_vertices(), -1);
  out.representative = VertexData<int>(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    int end = v;
    while (new_index[end] < 0 && survivor[end] < 0) {
      end = collapsed_into[end];
      if (end < 0) throw Error("mesh simplification: a vertex was removed by no recorded collapse");
    }
    const int target = new_index[end] >= 0 ? end : survivor[end];
    for (int w = v; w != end && survivor[w] < 0; w = collapsed_into[w]) survivor[w] = target;
    out.representative[v] = nearest_downhill(new_index[target], mesh.vertex(v));
  }
  return out;
}

}  // namespace patchseg
