// patchseg mannequin --out FILE: writes a procedural, labelled human figure.

#include <fstream>
#include <iostream>

#include "host/core/atomic_file.hpp"
#include "host/core/error.hpp"
#include "host/mesh/mannequin.hpp"
#include "host/mesh/mesh_writer.hpp"
#include "tools/commands/commands.hpp"

namespace patchseg::tools {

void add_mannequin_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("mannequin", "Write a procedural human figure with per-vertex part labels");
  struct Args {
    std::string out;
    std::string labels;
    MannequinOptions options;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--out,-o", args->out, "Mesh file to write (.ply gets labels and colours; .obj, .off)")->required();
  cmd->add_option("--labels", args->labels, "Also write one label (1..8) per vertex per line to this file");
  cmd->add_option("--seed", args->options.seed, "Pose seed; 0 is the rest pose")->capture_default_str();
  cmd->add_option("--pose-variation", args->options.pose_variation, "Largest random joint change, radians")
      ->capture_default_str();
  cmd->add_option("--cell-size", args->options.cell_size, "Marching grid spacing (figure is ~1.8 tall)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            MannequinOptions o;
            if (!CLI::detail::lexical_cast(text, o.cell_size)) return "not a number: " + text;
            try {
              check_mannequin_options(o);
              return {};
            } catch (const Error& e) {
              return e.what();
            }
          },
          "SIZE"))
      ->capture_default_str();
  cmd->callback([args] {
    const Mannequin figure = make_mannequin(args->options);
    MeshAttributes attributes;
    attributes.vertex_labels = figure.vertex_labels;
    write_mesh(args->out, figure.mesh, attributes);
    if (!args->labels.empty())
      write_file_atomically(args->labels, [&](std::ostream& out) {
        for (int label : figure.vertex_labels) out << label << '\n';
      });
    std::cout << "wrote " << args->out << ": " << figure.mesh.num_vertices() << " vertices, " << figure.mesh.num_faces()
              << " faces\n";
  });
}

}  // namespace patchseg::tools
