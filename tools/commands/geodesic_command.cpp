// patchseg geodesic MESH --source I [--radius R] --out FILE: exact (ICH)
// geodesic distances from one vertex of the validated working mesh, one line
// per vertex ("inf" where not reached), written atomically.

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

#include "host/core/atomic_file.hpp"
#include "host/mesh/mesh_validation.hpp"
#include "pipeline/mesh_geodesic.hpp"
#include "tools/commands/commands.hpp"

namespace patchseg::tools {
namespace {

struct GeodesicArgs {
  std::string mesh;
  int source = -1;
  double radius = std::numeric_limits<double>::infinity();
  std::string out;
};

void write_distances(const std::string& path, const VertexData<double>& distance) {
  write_file_atomically(path, [&](std::ostream& file) {
    char buffer[32];
    for (const double d : distance) {
      if (std::isinf(d)) {
        file << "inf\n";
      } else {
        std::snprintf(buffer, sizeof buffer, "%.17g\n", d);
        file << buffer;
      }
    }
  });
}

}  // namespace

void add_geodesic_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("geodesic", "Exact geodesic distances (ICH) from one vertex, one per line");
  auto args = std::make_shared<GeodesicArgs>();
  cmd->add_option("mesh", args->mesh, "Mesh file (.obj .off .ply .stl)")->required();
  cmd->add_option("--source", args->source, "Source vertex index (of the file's vertices)")->required();
  cmd->add_option("--radius", args->radius, "Stop at this geodesic distance, in mesh units (default: no limit)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", args->out, "Output file: one distance per vertex per line, \"inf\" where not reached")
      ->required();
  cmd->callback([args] {
    const ValidatedMesh mesh = load_mesh(args->mesh);
    GeodesicOptions options;
    options.max_distance = args->radius;
    const GeodesicResult result = pipeline::mesh_geodesic(mesh, args->source, options);
    write_distances(args->out, result.distance);
  });
}

}  // namespace patchseg::tools
