// The ten states of the thesis's machine, each with its own steps and memory. Internal to
// behaviors/; docs/behaviors.md describes what each does. C++14.
#pragma once

#include <cstdint>

#include "state_context.hpp"

namespace coop {
namespace states {

/// SEARCH: heading by trial from the Observer positions of our top marker.
class Search : public State {
 public:
  explicit Search(std::uint64_t seed) : rng_(seed) {}
  void enter(StateContext& c, double now_s, bool resuming) override;
  Next tick(StateContext& c, double now_s) override;
  double heading_image_rad() const { return heading_img_rad_; }
  bool heading_known() const { return heading_known_; }

 private:
  enum class Step : std::uint8_t { kSpin, kStraight };
  void random_spin(StateContext& c, double now_s);
  void start_leg(StateContext& c, double duration_s, double now_s);
  void end_leg(StateContext& c, double now_s);
  void spin(StateContext& c, double ccw_rad, double now_s);

  SplitMix64 rng_;  ///< the random spins: a trial repeats exactly for its seed
  Step step_ = Step::kSpin;
  double step_deadline_s_ = 0.0;
  PixelPoint leg_start_;
  double leg_s_ = 0.0;
  double heading_img_rad_ = 0.0;  ///< atan2(dy, dx) in image axes (y down)
  bool heading_known_ = false;
  double last_turn_img_rad_ = 0.0;
  /// Robot CCW rotation per radian of image angle: −1 for an unmirrored overhead view (y down);
  /// flipped when a turn moves the bearing error the wrong way (turn, check, correct).
  double ccw_per_image_rad_ = -1.0;
};

class Approach : public State {
 public:
  void enter(StateContext& c, double now_s, bool resuming) override;
  Next tick(StateContext& c, double now_s) override;

 private:
  double deadline_s_ = 0.0;
  double last_red_s_ = 0.0;
};

class Reposition : public State {
 public:
  void enter(StateContext& c, double now_s, bool resuming) override;
  Next tick(StateContext& c, double now_s) override;

 private:
  bool beyond_box_end(const StateContext& c) const;  ///< our marker past one of the box's

  double deadline_s_ = 0.0;
  SquareUp square_;
};

class ReadyToPush : public State {
 public:
  void enter(StateContext& c, double now_s, bool resuming) override;
  Next tick(StateContext& c, double now_s) override;

 private:
  bool docked_behind_peer(const StateContext& c) const;  ///< the Observer: the peer is ahead

  double deadline_s_ = 0.0;  ///< waiting for valid Observer points ends here
};

/// ALIGN BOX: one robot at a time pushes its end while Δ shrinks.
class AlignBox : public State {
 public:
  void enter(StateContext& c, double now_s, bool resuming) override;
  Next tick(StateContext& c, double now_s) override;

 private:
  enum class Step : std::uint8_t { kDecide, kPush, kSettle, kSquare, kWait };
  Next decide(StateContext& c, double now_s);
  Next settle(StateContext& c, double now_s);
  Next square_up(StateContext& c, double now_s);  ///< between pushes: square up, push again
  void start_push(StateContext& c, double now_s);
  void wait_for_peer(StateContext& c);
  bool memory_says_wrong_end(StateContext& c);  ///< leave this turn to the peer?

  Step step_ = Step::kDecide;
  double entered_s_ = 0.0;
  double push_end_s_ = 0.0;      ///< the running push ends here
  double square_end_s_ = 0.0;    ///< squaring up between pushes gives up here
  double yield_until_s_ = -1.0;  ///< our hold-off after yielding; outlives the visit
  bool yield_pending_ = false;   ///< yielded; align_yield_docked: the hold-off starts docked
  bool by_trial_ = false;        ///< unseen_box_trial_push: push once without Observer points
  BoxMeasure saved_;             ///< D1, D2 before the push
  IrBaseline baseline_;
  PushSettle settle_;
  SquareUp square_;
};

/// COOPERATIVE PUSH: wait until every peer is WAITING, push for T together, settle, judge.
class CooperativePush : public State {
 public:
  void enter(StateContext& c, double now_s, bool resuming) override;
  Next tick(StateContext& c, double now_s) override;
  double last_push_s() const { return last_push_s_; }

 private:
  enum class Step : std::uint8_t { kWait, kPush, kSettle };
  Next wait(StateContext& c, double now_s);
  Next push_done(StateContext& c, double now_s);        ///< again, READY, or BACKOFF
  Next blind_push_done(StateContext& c, double now_s);  ///< the Observer lost: again or BACKOFF
  void wait_again(StateContext& c, double now_s);
  bool backoff_after_this_push(const StateContext& c) const;

  Step step_ = Step::kWait;
  double wait_end_s_ = 0.0;  ///< the peer wait times out here
  double push_end_s_ = 0.0;
  double last_push_s_ = 0.0;
  int stalled_pushes_ = 0;  ///< pushes in a row that made no progress; outlives the visit
  BoxMeasure saved_;        ///< D1, D2 before the push
  IrBaseline baseline_;
  PushSettle settle_;
};

/// BACKOFF: reverse backoff_distance_m; no red then, reverse on (backoff_look_m) until red shows.
class Backoff : public State {
 public:
  void enter(StateContext& c, double now_s, bool resuming) override;
  Next tick(StateContext& c, double now_s) override;

 private:
  bool clear_behind(const StateContext& c) const;

  double end_s_ = 0.0;       ///< backoff_distance_m reversed
  double look_end_s_ = 0.0;  ///< backoff_look_m farther reversed: give up looking
};

/// GO AROUND BOX: IR wall following around the box to the side away from the goal.
class GoAround : public State {
 public:
  void enter(StateContext& c, double now_s, bool resuming) override;
  Next tick(StateContext& c, double now_s) override;

 private:
  enum class Step : std::uint8_t { kCloseIn, kSpin, kFollow, kTurnIn };
  Next close_in(StateContext& c, double target, double now_s);
  Next follow(StateContext& c, double target, double now_s);
  void spin(StateContext& c, double ccw_rad, double now_s);
  void drive_sided(StateContext& c, double left_mps, double right_mps);

  Step step_ = Step::kCloseIn;
  int side_ = 1;  ///< +1: the box on our right; −1: on our left (turned back once)
  bool reversed_ = false;
  double step_deadline_s_ = 0.0;
  double deadline_s_ = 0.0;        ///< the whole go-around gives up here
  double correct_since_s_ = -1.0;  ///< on the correct side since (−1: not)
  double contact_s_ = 0.0;         ///< the box last within IR range
  bool to_long_face_ = false;      ///< entered at the box's narrow end: stop beside a long face
};

class Jerk : public State {
 public:
  void enter(StateContext& c, double now_s, bool resuming) override;
  Next tick(StateContext& c, double now_s) override;

 private:
  int pulse_ = 0;
  double pulse_end_s_ = 0.0;
};

/// STOPPED: wheels still until the Observer's data is fresh again, then back to `resume`.
class Stopped : public State {
 public:
  explicit Stopped(BehaviorState resume) : resume_(resume) {}
  void interrupt(BehaviorState state) { resume_ = state; }
  BehaviorState resume_state() const { return resume_; }
  void enter(StateContext& c, double now_s, bool resuming) override;
  Next tick(StateContext& c, double now_s) override;

 private:
  BehaviorState resume_;
};

}  // namespace states
}  // namespace coop
