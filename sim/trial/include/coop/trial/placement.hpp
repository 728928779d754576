// Per-trial placement: draws the randomised poses of a scenario (box, goal, robots), docks the
// robots behind the box for experiments A–D, and checks that nothing overlaps.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/sim/scenario.hpp"

namespace coop::trial {

/// No collision-free placement was found within the attempt limit.
class PlacementError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Rejection sampling gives up after this many draws.
constexpr int kMaxPlacementAttempts = 2000;

/// Docked robots stand this far (metres) from the box face, and at this fraction of the box
/// length either side of its centre ("one towards each end").
constexpr double kDockGapM = 0.004;
constexpr double kDockEndFraction = 0.33;

struct Placement {
  sim::Pose2 box;
  sim::Pose2 goal;
  std::vector<sim::Pose2> robots;  ///< scenario robot order
  bool docked = false;             ///< robots start docked behind the box
  int attempts = 0;                ///< draws until accepted (1 = first draw)
};

/// Draws a placement with the given seed. Throws PlacementError (naming the scenario and what
/// kept colliding) if no draw passes within kMaxPlacementAttempts.
Placement draw_placement(const sim::Scenario& scenario, std::uint64_t seed);

/// The scenario with the placement's poses written in.
sim::Scenario apply_placement(const sim::Scenario& scenario, const Placement& placement);

/// The trial's worn floor: the scenario's patches and bumps plus those that
/// experiment.randomise.floor draws with `seed` (uniform over the arena; bumps keep clear of
/// the robots' start positions, so no robot starts trapped).
sim::FloorConfig draw_floor(const sim::Scenario& scenario, const Placement& placement,
                            std::uint64_t seed);

/// The poses of two robots docked behind a box (side away from the goal, facing it, one towards
/// each end); robot k of n is spread over [-kDockEndFraction, +kDockEndFraction] of the length.
std::vector<sim::Pose2> docked_robot_poses(const sim::Scenario& scenario, const sim::Pose2& box,
                                           const sim::Pose2& goal, int robot_count);

/// Empty if the placement is collision-free with the scenario's clearance, else what collides
/// (e.g. "box–goal", "robot 1–wall").
std::string placement_conflict(const sim::Scenario& scenario, const Placement& placement);

/// Unit normal of the box's long side that faces away from the goal (the pushing side).
sim::Vec2 away_from_goal_normal(const sim::Pose2& box, const sim::Pose2& goal);

}  // namespace coop::trial
