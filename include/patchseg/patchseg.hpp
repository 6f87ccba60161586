#pragma once
// PatchSeg's public C++ API: read a mesh, label its body parts, write the
// files `patchseg segment` writes. Standard types only; the implementation
// (libpatchseg) links everything else privately.
//
//   #include <patchseg/patchseg.hpp>
//   patchseg::api::Segmenter segmenter;  // the bundled model, the default device
//   const patchseg::api::Mesh mesh = patchseg::api::Mesh::read("scan.obj");
//   const patchseg::api::Segmentation s = segmenter.segment(mesh);
//   patchseg::api::write_outputs("scan.ply", mesh, s);
//
// Every function throws patchseg::api::Error on failure, with the message the
// command line prints and the category of its exit code.
//
// Body-part labels are 1..8 (named by body_part_name), 0 for an element left
// unlabelled.

#include <cstddef>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(PATCHSEG_API_BUILD)
#define PATCHSEG_API __attribute__((visibility("default")))
#else
#define PATCHSEG_API
#endif

namespace patchseg::api {

namespace detail {
struct Access;  // the implementation's view of the classes below
}

// What went wrong, by the exit code `patchseg` gives it.
enum class ErrorKind {
  kInternal = 1,  // a bug
  kUsage = 2,     // an option value that cannot be used
  kInput = 3,     // a file that cannot be read or a mesh the method cannot process
  kDevice = 4,    // an OpenCL device, driver or kernel problem
};

class PATCHSEG_API Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message);
  ErrorKind kind() const { return kind_; }
  int exit_code() const { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

inline constexpr int kNumBodyParts = 8;  // labels 1..kNumBodyParts

// "head", "torso", ... for 1..8; "unlabelled" for 0. Throws Error (kUsage) for
// any other label.
PATCHSEG_API std::string body_part_name(int label);

// A validated triangle mesh: polygons fan-split into triangles, repairs made
// as docs/MESH_VALIDATION.md says (the vertices and triangles stay the
// input's; the repairs apply to the surface the method works on).
class PATCHSEG_API Mesh {
 public:
  // An OBJ, OFF, PLY or STL file. Throws Error (kInput) naming the file when it
  // cannot be read or has a fatal problem (no faces, NaNs, bad indices).
  static Mesh read(const std::string& path);
  // vertices  #V*3 positions, x y z per vertex, in any unit of length
  // faces     #F*3 vertex indices (0-based) per triangle
  // `name` stands for a file name in messages. Throws Error (kInput) like read.
  static Mesh from_arrays(const std::vector<double>& vertices, const std::vector<int>& faces,
                          const std::string& name = "mesh");

  Mesh(Mesh&&) noexcept;
  Mesh& operator=(Mesh&&) noexcept;
  ~Mesh();

  const std::string& name() const;  // the path, or the name given to from_arrays
  std::size_t num_vertices() const;
  std::size_t num_faces() const;         // triangles
  std::vector<double> vertices() const;  // #V*3, row-major
  std::vector<int> faces() const;        // #F*3, row-major
  // The validation's findings, one line each ("warning: open boundary: ...").
  std::vector<std::string> issues() const;

 private:
  struct Impl;
  explicit Mesh(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  friend struct detail::Access;
};

struct SegmenterOptions {
  // Model checkpoints (.psm); several average their probabilities. Empty: the
  // file $PATCHSEG_MODEL names, else the model installed with the library
  // (<prefix>/share/patchseg/models/default.psm).
  std::vector<std::string> models;
  // OpenCL device: an index or a name substring, as `patchseg devices` lists
  // them. Empty: $PATCHSEG_DEVICE, else the first device.
  std::string device;
};

enum class FaceVote {
  kProbability,  // the part of the largest mean corner probability, smoothed over faces
  kMajority,     // the paper's majority of the corners' labels
};
enum class TieBreak {
  kRandom,     // kMajority's three-way ties: a random corner (reproducible), the paper's rule
  kConfident,  // the corner of the most confident vertex
};

// How one mesh is segmented; a default-constructed value holds the defaults
// of `patchseg segment` (its --help and docs/METHOD.md say why).
struct PATCHSEG_API SegmentOptions {
  SegmentOptions();

  int max_vertices;                 // larger meshes classified on a simplification to this many; 0: never
  int smoothing_iterations;         // of the vertex probabilities over the edges; 0: plain argmax
  double prior_exponent;            // class-prior adaptation, 0 (off) .. 10
  bool mirror_average;              // average each grid's probabilities with its mirror image
  FaceVote face_vote;               // how faces get their labels
  int face_smoothing_iterations;    // kProbability: of the face probabilities over the faces
  TieBreak tie_break;               // kMajority only
  double min_component_share;       // components of less area than this share of the largest are debris
  bool label_left_out;              // debris and vertices in no face: the nearest body point's label, or 0
  std::size_t max_grid_memory_mib;  // grid maps held at once; larger meshes go in vertex chunks
  // Called after each chunk with (grids classified, grids in all).
  std::function<void(int done, int total)> on_progress;
};

// The labels of one mesh; #V and #F are the mesh's num_vertices() and num_faces().
struct Segmentation {
  int classes = 0;                          // C, the model's part count (8)
  std::vector<int> vertex_labels;           // #V labels 1..C, 0 where left unlabelled
  std::vector<float> vertex_confidence;     // #V probability of each vertex's label
  std::vector<float> vertex_probabilities;  // #V*C, row-major, after the prior and the smoothing
  std::vector<int> face_labels;             // #F labels 1..C (by the face vote), 0 where left unlabelled
  std::vector<float> face_probabilities;    // #F*C, row-major: the mean of the face's corners' rows
  int classified_vertices = 0;              // vertices classified (fewer after a simplification)
  int chunks = 0;                           // vertex chunks the grids were made in
  // What the segmentation left out or found ("150 debris components ...
  // took the labels of the nearest point of the body surface"), one line each.
  std::vector<std::string> warnings;
};

class PATCHSEG_API Segmenter {
 public:
  // Opens the device and reads the models. Throws Error: kInput naming a
  // model that is missing or damaged, kDevice when no device matches, kUsage
  // for a bad PATCHSEG_* environment value.
  explicit Segmenter(const SegmenterOptions& options = {});
  Segmenter(Segmenter&&) noexcept;
  Segmenter& operator=(Segmenter&&) noexcept;
  ~Segmenter();

  // Throws Error (kInput naming the mesh) when it has no body the method can
  // process, (kUsage) for an option out of range.
  Segmentation segment(const Mesh& mesh, const SegmentOptions& options = {});

  int classes() const;
  const std::vector<std::string>& models() const;  // the checkpoints in use

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct OutputOptions {
  bool picture = true;   // write OUT.png
  int image_size = 512;  // pixels per view of the picture
};

// `out` (a .ply in an existing folder) and beside it OUT.vertex.txt,
// OUT.face.txt, OUT.confidence.txt and OUT.png, as `patchseg segment` writes
// them, each atomically. Throws Error (kInput naming `out`) for another
// extension or a missing folder, (kUsage) when `segmentation` is not of
// `mesh`'s size.
PATCHSEG_API void write_outputs(const std::string& out, const Mesh& mesh, const Segmentation& segmentation,
                                const OutputOptions& options = {});

}  // namespace patchseg::api
