#pragma once
// A small software renderer of triangle meshes: orthographic view, z-buffer,
// per-face colours with two-sided Lambert shading (light from the camera),
// optional wireframe. For pictures (patches, segmentations seen from front
// and back), not for speed.

#include "host/mesh/triangle_mesh.hpp"
#include "host/render/rgb_image.hpp"

namespace patchseg {

struct MeshView {
  // Viewing direction, from the camera into the scene (need not be unit).
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();
  // Up in the picture (projected orthogonally to the direction).
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  // The sphere to frame; a radius <= 0 frames the mesh's bounding box.
  Eigen::Vector3d focus_center = Eigen::Vector3d::Zero();
  double focus_radius = 0.0;
};

struct MeshRenderOptions {
  int width = 512;   // pixels
  int height = 512;  // pixels
  Rgb background{255, 255, 255};
  double ambient = 0.3;  // shading = ambient + (1 - ambient) |n . view|
  bool wireframe = false;
  Rgb wire_color{40, 40, 40};
};

// The front view of a human along -z with +y up, and the back view.
MeshView front_view();
MeshView back_view();

// Views of a standing figure in any orientation: up along the longest side
// of the bounding box, looking along the shortest (front: towards -axis).
MeshView upright_front_view(const TriangleMesh& mesh);
MeshView upright_back_view(const TriangleMesh& mesh);

// Renders `mesh` with one colour per face (#F entries).
RgbImage render_mesh(const TriangleMesh& mesh, const FaceData<Rgb>& face_colors, const MeshView& view = {},
                     const MeshRenderOptions& options = {});

// Two renders side by side, `left` then `right` (front and back, say).
RgbImage render_side_by_side(const TriangleMesh& mesh, const FaceData<Rgb>& face_colors, const MeshView& left,
                             const MeshView& right, const MeshRenderOptions& options = {});

}  // namespace patchseg
