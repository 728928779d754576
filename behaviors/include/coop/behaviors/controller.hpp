// The thesis's behaviour-based state machine for one robot. C++14; sees only platform/.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "coop/behaviors/box_math.hpp"
#include "coop/behaviors/params.hpp"
#include "coop/behaviors/red_blob.hpp"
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
const char* to_string(Status status);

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
  ~Controller();
  Controller(Controller&&) noexcept;
  Controller& operator=(Controller&&) noexcept;

  /// One control tick at time `now_s` (seconds, the platform's clock, non-decreasing):
  /// reads the robot's sensors, updates the state machine, commands the wheels. Never blocks.
  void tick(double now_s, Robot& robot);

  BehaviorState state() const;
  Status status() const;  ///< our coordination flag as last published
  const std::vector<Transition>& transitions() const;
  /// Seconds spent in each state so far, indexed by BehaviorState.
  const std::vector<double>& time_in_state_s() const;

  /// D1, D2 and Δ as last computed from the Observer's points (for logs).
  const BoxMeasure& last_measure() const;
  /// The push duration T of the last COOPERATIVE PUSH, seconds (0 before the first).
  double last_push_duration_s() const;
  /// The eye's red blob a state last read (a tick whose state does not look reads no frame).
  const RedBlob& last_blob() const;
  /// BACKOFFs in a row since the robot last docked (READY TO PUSH).
  int backoff_streak() const;
  /// SEARCH's last heading estimate, radians in Observer image axes (atan2(dy, dx), y down);
  /// meaningful only when search_heading_known().
  double search_heading_image_rad() const;
  bool search_heading_known() const;
  /// The wheel command of the last tick, m/s.
  double command_left_mps() const;
  double command_right_mps() const;
  /// Pushes started so far, COOPERATIVE PUSH and ALIGN BOX together.
  int pushes() const;
  /// Times a peer's flag went stale (older than peer_max_age_s) and was taken as INACTIVE.
  int peer_flags_expired() const;

 private:
  // The frame (sensing, transitions, time accounting) and the states, each with its own
  // memory (behaviors/src/states.hpp).
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coop
