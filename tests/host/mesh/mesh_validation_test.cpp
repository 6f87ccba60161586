#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "host/core/error.hpp"
#include "host/mesh/mesh_geometry.hpp"
#include "host/mesh/mesh_stats.hpp"
#include "host/mesh/mesh_validation.hpp"

using namespace patchseg;

namespace {

std::string mesh_file(const std::string& name) { return std::string(PATCHSEG_TEST_DATA) + "/mesh/" + name; }

// Loading must fail with an InputError whose message names the file and contains `fragment`.
void require_fatal(const std::string& name, const std::string& fragment) {
  INFO(name);
  try {
    load_mesh(mesh_file(name));
    FAIL("no error for " << name);
  } catch (const InputError& e) {
    const std::string message = e.what();
    CHECK(message.find(name) != std::string::npos);
    CHECK(message.find(fragment) != std::string::npos);
  }
}

const MeshIssue* find_issue(const ValidatedMesh& mesh, MeshProblem problem) {
  for (const auto& issue : mesh.issues)
    if (issue.problem == problem) return &issue;
  return nullptr;
}

}  // namespace

TEST_CASE("the four formats read the same tetrahedron", "[mesh][reader]") {
  for (const char* name : {"tetrahedron.obj", "tetrahedron.off", "tetrahedron.ply", "tetrahedron.stl",
                           "tetrahedron_binary_little_endian.ply", "tetrahedron_binary_big_endian.ply"}) {
    INFO(name);
    const ValidatedMesh mesh = load_mesh(mesh_file(name));
    CHECK(mesh.input.num_vertices() == 4);
    CHECK(mesh.input.num_faces() == 4);
    CHECK(mesh.issues.empty());
    CHECK(signed_volume(mesh.working) == Approx(1.0 / 6.0));
  }
}

TEST_CASE("fatal problems name the file and the problem", "[mesh][validation]") {
  require_fatal("empty_file.obj", "empty");
  require_fatal("no_faces.obj", "0 faces");
  require_fatal("nan_coordinate.obj", "NaN or Inf");
  require_fatal("inf_coordinate.off", "NaN or Inf");
  require_fatal("index_out_of_range.obj", "out of range");
  require_fatal("negative_index.obj", "out of range");
  require_fatal("huge_counts.off", "declares");
  require_fatal("truncated.off", "declares");
  require_fatal("truncated_faces.off", "ends after 2 of 4 faces");
  require_fatal("broken_header.ply", "lacks a scalar x, y or z property");
  require_fatal("second_format_line.ply", "line 3: a second format line");
  require_fatal("truncated_binary.ply", "the file ends in face 2 of the 4");
  require_fatal("fractional_index.ply", "face 1: '1.5' is not a value of the property's integer type");
  require_fatal("text_after_end_header.ply", "text after end_header");
  require_fatal("unknown_format.xyz", "unknown mesh format");
  require_fatal("coincident_points.obj", "every face has zero area");
  require_fatal("collinear_points.obj", "every face has zero area");
  require_fatal("does_not_exist.obj", "no such file");
}

TEST_CASE("repairs keep the input and fix the working mesh", "[mesh][validation]") {
  SECTION("polygons are fan-split") {
    const ValidatedMesh mesh = load_mesh(mesh_file("cube_quads.obj"));
    CHECK(mesh.input.num_faces() == 12);
    CHECK(mesh.input_face_polygon[11] == 5);
    REQUIRE(find_issue(mesh, MeshProblem::kPolygonTriangulated));
    CHECK(find_issue(mesh, MeshProblem::kPolygonTriangulated)->count == 6);
    CHECK(total_area(mesh.working) == Approx(6.0));
    CHECK(signed_volume(mesh.working) == Approx(1.0));
  }
  SECTION("duplicates are dropped") {
    const ValidatedMesh mesh = load_mesh(mesh_file("duplicate_face.obj"));
    CHECK(mesh.input.num_faces() == 5);
    CHECK(mesh.working.num_faces() == 4);
    CHECK(find_issue(mesh, MeshProblem::kDuplicateFace)->severity == Severity::kRepaired);
  }
  SECTION("faces with a repeated vertex are dropped") {
    const ValidatedMesh mesh = load_mesh(mesh_file("repeated_vertex.obj"));
    CHECK(mesh.working.num_faces() == 4);
    CHECK(mesh.has(MeshProblem::kRepeatedVertexInFace));
  }
  SECTION("faces past the second on an edge are dropped") {
    const ValidatedMesh mesh = load_mesh(mesh_file("non_manifold_edge.obj"));
    CHECK(mesh.working.num_faces() == 2);
    CHECK(mesh.working_to_input_face[1] == 1);
    CHECK(find_issue(mesh, MeshProblem::kNonManifoldEdge)->count == 1);
    CHECK(compute_mesh_stats(mesh).non_manifold_edges == 1);
    CHECK_FALSE(mesh.has(MeshProblem::kInvertedOrientation));  // flat: no inside to face
  }
  SECTION("a flipped face is turned back") {
    const ValidatedMesh mesh = load_mesh(mesh_file("inconsistent_orientation.obj"));
    CHECK(find_issue(mesh, MeshProblem::kInconsistentOrientation)->count == 1);
    CHECK(signed_volume(mesh.working) == Approx(1.0 / 6.0));
  }
  SECTION("an inside-out mesh is turned outward") {
    const ValidatedMesh mesh = load_mesh(mesh_file("inverted.obj"));
    CHECK(mesh.has(MeshProblem::kInvertedOrientation));
    CHECK(signed_volume(mesh.input) == Approx(-1.0 / 6.0));
    CHECK(signed_volume(mesh.working) == Approx(1.0 / 6.0));
  }
}

TEST_CASE("warnings leave the mesh as it is", "[mesh][validation]") {
  const auto check_warning = [](const std::string& name, MeshProblem problem, int count) {
    INFO(name);
    const ValidatedMesh mesh = load_mesh(mesh_file(name));
    const MeshIssue* issue = find_issue(mesh, problem);
    REQUIRE(issue);
    CHECK(issue->severity == Severity::kWarning);
    CHECK(issue->count == count);
    CHECK(mesh.working.num_faces() == mesh.input.num_faces());
  };
  check_warning("isolated_vertex.obj", MeshProblem::kIsolatedVertex, 1);
  check_warning("zero_area_face.obj", MeshProblem::kZeroAreaFace, 1);
  check_warning("non_manifold_vertex.obj", MeshProblem::kNonManifoldVertex, 1);
  check_warning("two_components.obj", MeshProblem::kSeveralComponents, 2);
  check_warning("open_boundary.obj", MeshProblem::kOpenBoundary, 3);
}

TEST_CASE("stats of the files as written", "[mesh][stats]") {
  const MeshStats tetra = compute_mesh_stats(load_mesh(mesh_file("tetrahedron.off")));
  CHECK(tetra.edges == 6);
  CHECK(tetra.euler_characteristic == 2);
  CHECK(tetra.boundary_loops == 0);
  CHECK(tetra.manifold());
  CHECK(tetra.area == Approx(1.5 + std::sqrt(3.0) / 2.0));
  const MeshStats open = compute_mesh_stats(load_mesh(mesh_file("open_boundary.obj")));
  CHECK(open.boundary_loops == 1);
  CHECK(open.euler_characteristic == 1);
  const MeshStats bowtie = compute_mesh_stats(load_mesh(mesh_file("non_manifold_vertex.obj")));
  CHECK_FALSE(bowtie.manifold());
  CHECK(bowtie.components == 1);
}

TEST_CASE("binary STL with a wrong triangle count is refused", "[mesh][reader]") {
  const auto path = std::filesystem::temp_directory_path() / "patchseg_bad_count.stl";
  {
    std::ofstream out(path, std::ios::binary);
    std::string header(80, ' ');
    out.write(header.data(), 80);
    const std::uint32_t count = 1000000;
    out.write(reinterpret_cast<const char*>(&count), 4);
  }
  CHECK_THROWS_WITH(load_mesh(path.string()), Catch::Contains("declares 1000000 triangles"));
  std::filesystem::remove(path);
}

TEST_CASE("orientation and scale of a shared mesh", "[mesh][shared]") {
  const std::string path = std::string(PATCHSEG_SHARED_DATA) + "/human_seg/test/shrec__12.obj";
  if (!std::filesystem::exists(path)) {
    WARN("shared data absent: " << path);
    return;
  }
  const ValidatedMesh mesh = load_mesh(path);
  CHECK(mesh.has(MeshProblem::kInvertedOrientation));
  CHECK(signed_volume(mesh.working) > 0.0);
}
