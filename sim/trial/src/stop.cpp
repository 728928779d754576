#include "coop/trial/stop.hpp"

#include <cmath>

#include "coop/platform/math.hpp"
#include "coop/trial/placement.hpp"
#include "coop/trial/trial.hpp"

namespace coop::trial {

bool centroid_within_px(const ObserverPoints& p, double within_px) {
  if (!p.marker_a.valid || !p.marker_b.valid || !p.goal.valid) return false;
  const double cx = (p.marker_a.x_px + p.marker_b.x_px) / 2,
               cy = (p.marker_a.y_px + p.marker_b.y_px) / 2;
  return std::hypot(cx - p.goal.x_px, cy - p.goal.y_px) <= within_px;
}

bool robot_docked_correct_side(const sim::Scenario& sc, const sim::WorldSnapshot& snap, int index) {
  const sim::RobotSnapshot& r = snap.robots.at(static_cast<std::size_t>(index));
  const sim::Pose2& box = snap.box.pose;
  const sim::Vec2 n = away_from_goal_normal(box, snap.goal);
  const double dx = r.pose.x - box.x, dy = r.pose.y - box.y;
  // Beside the long side: the centre's projection on the box axis lies within the box.
  const double along = dx * std::cos(box.theta) + dy * std::sin(box.theta);
  if (std::abs(along) > sc.box.length_m / 2) return false;
  const double off = dx * n.x + dy * n.y;  // centre's distance from the axis, away from the goal
  if (off <= 0) return false;              // on the goal's side
  const double gap = off - sc.box.width_m / 2 - sc.robot_model.body_radius_m;
  if (!r.touching_box && gap > kDockedGapM) return false;
  // Facing the box: heading against the inward normal −n.
  const double want = std::atan2(-n.y, -n.x);
  const double err = std::remainder(r.pose.theta - want, kTwoPi);
  return std::abs(err) <= kDockedFacingToleranceRad;
}

StopCheck check_stop(const sim::Scenario& sc, const sim::WorldSnapshot& snap,
                     const ObserverPoints* frame) {
  const sim::StopCondition& stop = sc.experiment.stop;
  switch (stop.kind) {
    case sim::StopKind::kBoxTouchesGoal:
      if (snap.box_touches_goal) return {true, "box touches goal"};
      break;
    case sim::StopKind::kCentroidWithinPx:
      if (frame && centroid_within_px(*frame, stop.within_px))
        return {true, "box centroid within " + std::to_string(static_cast<int>(stop.within_px)) +
                          " px of goal"};
      if (stop.or_touches && snap.box_touches_goal) return {true, "box touches goal"};
      break;
    case sim::StopKind::kRobotDocked:
      for (std::size_t i = 0; i < snap.robots.size(); ++i)
        if (robot_docked_correct_side(sc, snap, static_cast<int>(i)))
          return {true,
                  "robot " + std::to_string(snap.robots[i].id) + " docked on the correct side"};
      break;
  }
  return {};
}

}  // namespace coop::trial
