#include "host/patch/center_fan.hpp"

#include <algorithm>
#include <cmath>

namespace patchseg {

CenterFan center_fan(const LocalPatch& patch) {
  CenterFan fan;
  const TriangleMesh& mesh = patch.mesh;
  // Incident faces as (face, next corner, previous corner), in face order.
  std::vector<CenterFan::Wedge> incident;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces(f, k) == 0) {
        CenterFan::Wedge w;
        w.face = f;
        w.first = mesh.faces(f, (k + 1) % 3);
        w.second = mesh.faces(f, (k + 2) % 3);
        incident.push_back(w);
      }
  if (incident.empty()) return fan;
  auto find_by_first = [&](int first) {
    return std::find_if(incident.begin(), incident.end(), [&](const CenterFan::Wedge& w) { return w.first == first; });
  };
  auto find_by_second = [&](int second) {
    return std::find_if(incident.begin(), incident.end(),
                        [&](const CenterFan::Wedge& w) { return w.second == second; });
  };
  // Walk backwards from the lowest face to the start of an open fan.
  std::size_t start = 0;
  {
    std::size_t current = 0;
    for (std::size_t steps = 0; steps < incident.size(); ++steps) {
      const auto prev = find_by_second(incident[current].first);
      if (prev == incident.end()) {
        start = current;
        break;
      }
      current = static_cast<std::size_t>(prev - incident.begin());
      if (current == 0) break;  // closed
    }
  }
  std::vector<char> used(incident.size(), 0);
  std::size_t current = start;
  const Eigen::Vector3d center = mesh.vertex(0);
  double angle = 0.0;
  while (!used[current]) {
    used[current] = 1;
    CenterFan::Wedge w = incident[current];
    const Eigen::Vector3d a = mesh.vertex(w.first) - center;
    const Eigen::Vector3d b = mesh.vertex(w.second) - center;
    w.start_angle = angle;
    w.corner_angle = std::atan2(a.cross(b).norm(), a.dot(b));
    angle += w.corner_angle;
    fan.wedges.push_back(w);
    const auto next = find_by_first(w.second);
    if (next == incident.end()) break;
    current = static_cast<std::size_t>(next - incident.begin());
    if (current == start) fan.closed = true;
  }
  fan.total_angle = angle;
  return fan;
}

}  // namespace patchseg
