// Tree → Scenario (types, units, ranges, unknown keys) and the checks across fields.
#pragma once

#include "coop/sim/scenario.hpp"
#include "tree.hpp"

namespace coop::sim::detail {

/// Reads every group; the struct's defaults stand for absent keys.
Scenario decode_scenario(const Node& root);

/// The world groups (arena, floor, box, goal, robot_model, robots).
void decode_world(const Node& root, Scenario& out);
/// The sensing and run groups (overhead, eye, observer, behavior, experiment, timing).
void decode_sensing(const Node& root, Scenario& out);

/// Cross-field checks: placement inside the arena, ranges, and the overhead camera's view and
/// lens. Errors point at the offending key's location in `root`.
void check_scenario(const Scenario& scenario, const Node& root);

}  // namespace coop::sim::detail
