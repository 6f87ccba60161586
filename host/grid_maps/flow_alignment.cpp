#include "host/grid_maps/flow_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"

namespace patchseg {
namespace {

double wrap(double angle, double period) {
  double a = std::fmod(angle, period);
  if (a < 0.0) a += period;
  return a >= period ? 0.0 : a;
}

}  // namespace

constexpr NamedValue<FlowAngleReference> kAngleReferenceNames[] = {{FlowAngleReference::kWedgeCentre, "wedge-centre"},
                                                                   {FlowAngleReference::kFirstEdge, "first-edge"}};

const char* to_string(FlowAngleReference reference) { return name_of(kAngleReferenceNames, reference); }

FlowAngleReference parse_flow_angle_reference(const std::string& name) {
  return value_named(kAngleReferenceNames, name, "flow angle reference");
}

FlowDirection flow_direction_at_center(const LocalPatch& patch, const CenterFan& fan, const FlowField& flow,
                                       const FlowAlignmentOptions& options) {
  FlowDirection result;
  if (fan.wedges.empty() || !(fan.total_angle > 0.0)) return result;
  const double total = fan.total_angle;
  const double to_turn = 2.0 * std::numbers::pi / total;
  const TriangleMesh& mesh = patch.mesh;
  const Eigen::Vector3d center = mesh.vertex(0);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double length_sum = 0.0;
  for (const CenterFan::Wedge& w : fan.wedges) {
    const Eigen::Vector3d a = mesh.vertex(w.first) - center;
    const Eigen::Vector3d b = mesh.vertex(w.second) - center;
    const Eigen::Vector3d normal = a.cross(b);
    const double area = 0.5 * normal.norm();
    if (!(area > 0.0)) continue;
    const Eigen::Vector3d e1 = a.normalized();
    const Eigen::Vector3d e2 = normal.normalized().cross(e1);
    const Eigen::Vector3d& g = flow.gradient[patch.mesh_face[w.face]];
    const double gx = g.dot(e1), gy = g.dot(e2);
    const double length = std::hypot(gx, gy);
    if (!(length > 0.0)) continue;
    const double from_edge = std::atan2(gy, gx);
    const double half = 0.5 * w.corner_angle;
    const double in_fan = options.angle_reference == FlowAngleReference::kWedgeCentre
                              ? half + std::remainder(from_edge - half, 2.0 * std::numbers::pi)
                              : from_edge;
    const double psi = (w.start_angle + in_fan) * to_turn;
    sum += area * length * Eigen::Vector2d(std::cos(psi), std::sin(psi));
    length_sum += area * length;
  }
  if (length_sum > 0.0 && sum.norm() >= options.min_flow_ratio * length_sum) {
    result.tangent_angle = wrap(std::atan2(sum.y(), sum.x()) / to_turn, total);
    result.source = FlowDirectionSource::kFlow;
    return result;
  }
  // Fallback: the fan edge of steepest change of u, pointing uphill.
  const double u0 = flow.potential[patch.mesh_vertex[0]];
  double best = 0.0;
  auto consider = [&](int corner, double angle) {
    const double length = (mesh.vertex(corner) - center).norm();
    if (!(length > 0.0)) return;
    const double slope = (flow.potential[patch.mesh_vertex[corner]] - u0) / length;
    if (std::abs(slope) > best) {
      best = std::abs(slope);
      result.tangent_angle = wrap(slope > 0.0 ? angle : angle + 0.5 * total, total);
      result.source = FlowDirectionSource::kSteepestEdge;
    }
  };
  for (const CenterFan::Wedge& w : fan.wedges) consider(w.first, w.start_angle);
  if (!fan.closed) consider(fan.wedges.back().second, total);
  if (result.source != FlowDirectionSource::kSteepestEdge) {
    result.tangent_angle = 0.0;
    result.source = FlowDirectionSource::kFirstEdge;
  }
  return result;
}

double map_angle_of_direction(const CenterFan& fan, const LocalPatch& patch, const PlanarMap& map,
                              double tangent_angle) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (fan.wedges.empty()) return nan;
  const CenterFan::Wedge* wedge = &fan.wedges.back();
  for (const CenterFan::Wedge& w : fan.wedges)
    if (tangent_angle < w.start_angle + w.corner_angle) {
      wedge = &w;
      break;
    }
  const double alpha = wedge->corner_angle;
  const double beta = std::clamp(tangent_angle - wedge->start_angle, 0.0, alpha);
  const Eigen::Vector3d center = patch.mesh.vertex(0);
  const double la = (patch.mesh.vertex(wedge->first) - center).norm();
  const double lb = (patch.mesh.vertex(wedge->second) - center).norm();
  const Eigen::Vector2d& o = map.uv[0];
  const Eigen::Vector2d& ma = map.uv[wedge->first];
  const Eigen::Vector2d& mb = map.uv[wedge->second];
  if (!(la > 0.0) || !(lb > 0.0) || !o.allFinite() || !ma.allFinite() || !mb.allFinite()) return nan;
  // Law of sines: the unit direction at angle beta inside the corner is
  // (sin(alpha - beta) a_hat + sin(beta) b_hat) / sin(alpha).
  const Eigen::Vector2d d = std::sin(alpha - beta) / la * (ma - o) + std::sin(beta) / lb * (mb - o);
  if (!(d.norm() > 0.0)) return nan;
  return std::atan2(d.y(), d.x());
}

FlowAlignment align_to_flow(const LocalPatch& patch, const FlowField& flow, const FlowAlignmentOptions& options,
                            PlanarMap& map) {
  FlowAlignment alignment;
  const CenterFan fan = center_fan(patch);
  alignment.direction = flow_direction_at_center(patch, fan, flow, options);
  const double angle = map_angle_of_direction(fan, patch, map, alignment.direction.tangent_angle);
  if (std::isfinite(angle)) {
    alignment.rotation = -angle;
    rotate_planar_map(map, alignment.rotation);
  }
  return alignment;
}

}  // namespace patchseg
