// The experiments' stop conditions (scenarios/README.md), evaluated on ground truth and on the
// Observer's latest frame.
#pragma once

#include <string>

#include "coop/platform/types.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"

namespace coop::trial {

struct StopCheck {
  bool stop = false;
  std::string reason;  ///< which condition held
};

/// Midpoint of the two markers within `within_px` of the goal point (all three detected).
bool centroid_within_px(const ObserverPoints& points, double within_px);

/// Robot `index` is docked at the box on the side away from the goal, facing it (ground truth):
/// its body within kDockedGapM of the long face (touching or not: the thesis's robot docks on
/// its IR), beside it, heading within kDockedFacingToleranceRad of the inward normal.
bool robot_docked_correct_side(const sim::Scenario& scenario, const sim::WorldSnapshot& snapshot,
                               int index);

/// The scenario's stop condition. `frame` is the Observer's latest frame (nullptr if none yet);
/// the pixel condition is checked on it.
StopCheck check_stop(const sim::Scenario& scenario, const sim::WorldSnapshot& snapshot,
                     const ObserverPoints* frame);

}  // namespace coop::trial
