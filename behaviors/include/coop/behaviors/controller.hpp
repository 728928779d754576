// The thesis's behaviour-based state machine for one robot. C++14; sees only platform/.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coop/behaviors/params.hpp"
#include "coop/platform/robot.hpp"

namespace coop {

enum class BehaviorState : std::uint8_t {
  kSearch,
  kApproach,
  kReposition,
  kReadyToPush,
  kAlignBox,
  kCooperativePush,
  kBackoff,
  kGoAround,
  kJerk,
  kStopped,  ///< waiting for fresh Observer data (stale feed)
};
constexpr int kBehaviorStateCount = 10;

const char* to_string(BehaviorState state);

/// One logged transition: when, from, to, and the stimulus that caused it.
struct Transition {
  double time_s;
  BehaviorState from;
  BehaviorState to;
  std::string stimulus;
};

class Controller {
 public:
  /// `seed` drives the controller's own random choices (SEARCH's probe direction), so a trial
  /// is reproducible. `initial` lets experiments A–D start docked (READY TO PUSH / REPOSITION).
  Controller(const BehaviorParams& params, int robot_id, std::uint64_t seed,
             BehaviorState initial = BehaviorState::kSearch);

  /// One control tick at time `now_s` (seconds, the platform's clock, non-decreasing):
  /// reads the robot's sensors, updates the state machine, commands the wheels. Never blocks.
  void tick(double now_s, Robot& robot);

  BehaviorState state() const;
  Status status() const;  ///< our coordination flag as last published
  const std::vector<Transition>& transitions() const;
  /// Seconds spent in each state so far, indexed by BehaviorState.
  const std::vector<double>& time_in_state_s() const;

 private:
  // Owned by the behaviours work: the state machine's members go here.
};

}  // namespace coop
