#pragma once
// Rotates a patch's planar map so that its +x axis follows the flow field at
// the patch centre (paper section 3.2: theta_v = AxisToV - AxisToBase -
// BaseToRef). BaseToRef is the flow's angle from the base edge in the
// surface, AxisToBase the base edge's angle in the map; here the flow
// direction is carried into the map through the mapped triangle it points
// into, which is the same rule for a conformal map and stays exact for the
// polar map and for maps that are not conformal.

#include <string>

#include "host/grid_maps/flow_field.hpp"
#include "host/param/planar_map.hpp"
#include "host/patch/center_fan.hpp"

namespace patchseg {

// Where a face gradient's angle around the centre is measured from. On a cone
// (angle sum != 2 pi) a direction that leaves its wedge has two readings, one
// past each edge, which differ by the angle deficit.
enum class FlowAngleReference : std::uint8_t {
  kWedgeCentre,  // from the middle of the face's wedge, at most half a turn
                 // either way: the same from either edge, so a mirrored mesh
                 // gets the mirrored alignment (default)
  kFirstEdge,    // from the wedge's first edge (caches and models made before
                 // the option): depends on the order of the fan
};

// "wedge-centre" or "first-edge": the names `preprocess --flow-angles` and the
// preprocess fingerprints use.
const char* to_string(FlowAngleReference reference);
// Throws patchseg::Error on any other name.
FlowAngleReference parse_flow_angle_reference(const std::string& name);

struct FlowAlignmentOptions {
  // The flow "vanishes" at the centre when the length of the area-weighted
  // mean of the fan's face gradients is below this fraction of the mean
  // gradient length (it cancels at sources and sinks) or is zero (flat u).
  double min_flow_ratio = 1e-3;
  FlowAngleReference angle_reference = FlowAngleReference::kWedgeCentre;
};

enum class FlowDirectionSource : std::uint8_t {
  kFlow,          // the averaged projected flow
  kSteepestEdge,  // fallback: the fan edge along which u changes fastest
                  // (towards increasing u)
  kFirstEdge,     // fallback when u is constant around the centre: the fan's first edge
};

struct FlowDirection {
  // Angle of the direction in the centre's unfolded tangent plane, radians in
  // [0, fan.total_angle), from the fan's first edge, counter-clockwise.
  double tangent_angle = 0.0;
  FlowDirectionSource source = FlowDirectionSource::kFirstEdge;
};

// phi projected into the centre's tangent plane: the face gradients of the
// fan, each expressed in the unfolded tangent plane (angle per
// options.angle_reference), rescaled to a full turn
// (angles times 2 pi / total_angle) and averaged with face-area weights.
FlowDirection flow_direction_at_center(const LocalPatch& patch, const CenterFan& fan, const FlowField& flow,
                                       const FlowAlignmentOptions& options = {});

// Angle in the map (radians, atan2 convention) of the tangent direction at
// `tangent_angle`: the direction is written in the fan wedge containing it as
// a combination of the wedge's two edges, and the same combination of the
// mapped edges is taken. NaN when the wedge's corners are unmapped.
double map_angle_of_direction(const CenterFan& fan, const LocalPatch& patch, const PlanarMap& map,
                              double tangent_angle);

struct FlowAlignment {
  FlowDirection direction;
  double rotation = 0.0;  // radians applied to the map (counter-clockwise)
};

// Rotates `map` so that the flow direction at the centre maps to +x. Where the
// mapped direction is undefined the map is left unrotated (rotation 0).
FlowAlignment align_to_flow(const LocalPatch& patch, const FlowField& flow, const FlowAlignmentOptions& options,
                            PlanarMap& map);

}  // namespace patchseg
