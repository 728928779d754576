// The arithmetic the behaviours do on Observer pixels and IR values. C++14, no platform state.
#pragma once

#include <cstdint>

#include "coop/behaviors/params.hpp"
#include "coop/platform/math.hpp"  // SplitMix64, the controller's generator
#include "coop/platform/types.hpp"

namespace coop {

/// D1, D2 (goal → marker A, B) and Δ = |D1 − D2|, all in Observer pixels.
struct BoxMeasure {
  bool valid = false;  ///< markers and goal all detected in the frame
  double d1_px = 0.0;
  double d2_px = 0.0;
  double delta_px = 0.0;
  /// Mean of D1 and D2: the box-goal distance the push duration is proportional to.
  double mean_px() const { return 0.5 * (d1_px + d2_px); }
};

BoxMeasure measure_box(const ObserverPoints& points);

/// Distance between two image points, pixels.
double distance_px(const PixelPoint& a, const PixelPoint& b);

/// T = clamp(k·(D1 + D2)/2, T_min, T_max), seconds.
double push_duration_s(const BehaviorParams& params, double d1_px, double d2_px);

/// Midpoint of the two markers (the box centroid in the image). Both markers must be valid.
PixelPoint box_centroid(const ObserverPoints& points);

/// Our robot's top marker in the Observer's points; invalid if absent.
PixelPoint find_robot_point(const ObserverPoints& points, int robot_id);

/// Is `robot` between the box and the goal? The robot is on the wrong side when it lies on the
/// goal's side of the box's long axis (the line through both markers) and not beyond either
/// marker by more than `margin_px` (a robot at the box's end is not in the way); when the goal is
/// within `margin_px` of that line (the box points at the goal) the test falls back to "the robot
/// is nearer the goal than the box centroid is". Needs the markers, the goal and `robot` valid.
bool robot_on_wrong_side(const ObserverPoints& points, const PixelPoint& robot, double margin_px);

/// For a robot already docked at the box: it is on the goal's side of the box's long axis, more
/// than `margin_px` off it (docked on the goal-side face, not on an end face), wherever along
/// the box it stands. False when the goal lies within `margin_px` of the axis. Needs the markers,
/// the goal and `robot` valid.
bool docked_on_goal_side(const ObserverPoints& points, const PixelPoint& robot, double margin_px);

/// Is `peer` between `robot` and the box (SPEC §5: BACKOFF "to make sure it is not the peer
/// ahead")? Both on the same side of the marker line, the peer nearer it by more than half their
/// separation (the peer lies ahead of us toward the box), and nearer us than we are to the line
/// (a robot docked at a face is 0.13 m off the line, two robots' centres at least 0.14 m apart:
/// never for two robots docked on the box). Needs both markers valid and apart, and both points.
bool peer_ahead(const ObserverPoints& points, const PixelPoint& robot, const PixelPoint& peer);

/// Where `robot` projects onto the marker line, as a fraction of the marker separation: 0 at
/// marker A, 1 at marker B (outside [0, 1] beyond them). Needs both markers valid and apart.
double along_box_fraction(const ObserverPoints& points, const PixelPoint& robot);

/// Angle of a pixel displacement, radians, atan2(dy, dx) in image axes (x right, y down).
double image_angle_rad(const PixelPoint& from, const PixelPoint& to);

/// Wraps an angle to (−π, π].
double wrap_angle_rad(double angle_rad);

/// Front IR value (0–1023) the Khepera IV reads at `distance_m` from white paper: the user
/// manual's response curve, linearly interpolated, floor reflection beyond 20 cm.
double ir_value_at_distance(double distance_m);

}  // namespace coop
