#pragma once
// Reads OBJ, OFF, PLY and STL files (STL through OpenMesh) into a polygon
// soup, keeping every face as written so that validation sees the file itself.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace patchseg {

struct PolygonSoup {
  std::vector<Eigen::Vector3d> points;     // positions as read
  std::vector<std::vector<int>> polygons;  // vertex indices as read (may be out of range)
};

// Throws InputError naming `path` when the file is missing, of an unknown
// format, or cannot be parsed.
PolygonSoup read_polygon_soup(const std::string& path);

// True for the extensions read_polygon_soup understands (.obj .off .ply .stl, any case).
bool is_mesh_file(const std::string& path);

}  // namespace patchseg
