// Fuzzes the repair of a raw scan: an OBJ read and validated, its body
// extracted (debris and vertices in no face left out, unit frame), and
// labels carried back to every vertex and face from made-up body
// probabilities (what `patchseg segment` does around the network).

#include "pipeline/body_mesh.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace patchseg;
  const std::string path = fuzz::write_input_file("input.obj", data, size);
  fuzz::expect_clean([&] {
    const ValidatedMesh mesh = load_mesh(path);
    const pipeline::BodyMesh body = pipeline::extract_body(mesh);
    VertexProbabilities probabilities(static_cast<std::size_t>(body.mesh.num_vertices()), 8);
    for (int v = 0; v < body.mesh.num_vertices(); ++v) probabilities(static_cast<std::size_t>(v), v % 8) = 1;
    FaceData<int> face_labels(static_cast<std::size_t>(body.vote_faces.rows()));
    for (std::size_t f = 0; f < face_labels.size(); ++f) face_labels[f] = 1 + static_cast<int>(f % 8);
    for (const bool label_left_out : {true, false}) {
      const pipeline::InputLabels labels =
          pipeline::carry_to_input(mesh, body, probabilities, face_labels, label_left_out);
      if (labels.probabilities.rows() != static_cast<std::size_t>(mesh.input.num_vertices()) ||
          labels.face_labels.size() != static_cast<std::size_t>(mesh.input.num_faces()))
        throw std::logic_error("labels do not cover the input");
      for (const int label : labels.face_labels) {
        if (label < 0 || label > 8 || (label_left_out && label == 0))
          throw std::logic_error("a face label out of range");
      }
    }
  });
  return 0;
}
