// What every behaviour state sees: this tick's readings, the wheel command and flag it sets,
// and the little memory that outlives one state. Internal to behaviors/. C++14.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "coop/behaviors/box_math.hpp"
#include "coop/behaviors/controller.hpp"
#include "coop/behaviors/params.hpp"
#include "coop/behaviors/red_blob.hpp"
#include "coop/platform/robot.hpp"

namespace coop {
namespace states {

/// One tick's readings, as the controller's sensing step left them.
struct Senses {
  ObserverPoints points;
  bool observer_fresh = false;
  BoxMeasure box;      ///< this tick's D1, D2, Δ (may be invalid)
  BoxMeasure measure;  ///< the last valid one
  PixelPoint self;     ///< our top marker in the Observer image
  IrReadings ir;
  std::vector<PeerStatus> peers;  ///< the others' flags, stale ones taken as INACTIVE
  /// The Observer is lost and the robot carries on with its own eye and IR (observer_fallback):
  /// no point above is valid; StateContext::decided holds the last Δ decision.
  bool blind = false;
};

/// Sign of D1 − D2 when our ALIGN push last made Δ grow (remember_wrong_end): ALIGN writes
/// it, COOPERATIVE PUSH and GO AROUND BOX forget it.
struct WrongEndMemory {
  int sign = 0;            ///< 0: nothing remembered
  bool left_turn = false;  ///< already left one turn to the peer because of it
  void forget() {
    sign = 0;
    left_turn = false;
  }
};

/// A state's answer to a tick: stay, or go to `state` (whose entry runs at once).
struct Next {
  bool go = false;
  BehaviorState state = BehaviorState::kSearch;
  const char* stimulus = "";
  bool resuming = false;  ///< back from STOPPED: the entry does not count a new BACKOFF
};
inline Next stay() {
  return Next();
}
// Field by field: GCC 4.9 (the Khepera SDK's) does not aggregate-initialise a struct with
// default member initialisers.
inline Next go_to(BehaviorState state, const char* stimulus, bool resuming = false) {
  Next next;
  next.go = true;
  next.state = state;
  next.stimulus = stimulus;
  next.resuming = resuming;
  return next;
}

/// The shared part of the controller that states read and write.
class StateContext {
 public:
  StateContext(const BehaviorParams& params, int robot_id)
      : params_(params), robot_id_(robot_id), blob_config_(RedBlobConfig::from_params(params)) {}

  const BehaviorParams& params() const { return params_; }
  int robot_id() const { return robot_id_; }
  const Senses& senses() const { return senses_; }
  Senses& senses_to_fill() { return senses_; }

  /// A new tick looks through `camera` (none: the eye reads dark). The frame is not taken yet.
  void look_through(Camera* camera) {
    camera_ = camera;
    eye_read_ = false;
  }
  /// The eye's red blob this tick: the camera's latest frame is read (and scanned if new) when a
  /// state first asks, so a tick whose state does not look costs no frame.
  const RedBlob& blob();
  /// The blob blob() last returned (no camera read).
  const RedBlob& last_blob() const { return blob_; }

  void drive(double left_mps, double right_mps) {
    left_mps_ = left_mps;
    right_mps_ = right_mps;
  }
  /// Starts a timed spin in place (counter-clockwise for ccw_rad > 0); returns its length, s.
  double spin(double ccw_rad);
  double left_mps() const { return left_mps_; }
  double right_mps() const { return right_mps_; }

  Status status() const { return status_; }
  void set_status(Status status) { status_ = status; }

  /// BACKOFFs in a row since the robot last docked.
  int backoff_streak = 0;
  /// READY TO PUSH visits in a row that backed off for want of Observer points.
  int unseen_box_streak = 0;
  /// READY TO PUSH sends ALIGN BOX to push by trial without points; ALIGN BOX clears it on entry.
  bool align_by_trial = false;
  /// Pushes started (COOPERATIVE PUSH and ALIGN BOX).
  int pushes = 0;
  WrongEndMemory wrong_end;
  /// REPOSITION met the box's narrow end (narrow_end_go_around): the next GO AROUND BOX goes
  /// on to a long face. GO AROUND BOX reads and clears it on entry.
  bool around_to_long_face = false;
  /// D1, D2, Δ of the box at rest when READY TO PUSH last decided, or a COOPERATIVE PUSH last
  /// started (frames taken during a push show the box turning): what a blind robot goes on.
  BoxMeasure decided;

  // Questions on this tick's readings.
  int ir_front() const;
  int ir_front_max() const;  ///< largest of front-left, front and front-right
  int ir_diff() const;       ///< IR_FL − IR_FR
  /// IR_FRONT > max and |IR_FL − IR_FR| ≤ δ (or a diagonal sees past the box's end); `slack`
  /// widens both bands (hysteresis once docked).
  bool docked(double slack = 0.0) const;
  /// Front against something, no diagonal on a flat face, one diagonal above the floor: the box's
  /// end met at a slant (against the round peer both diagonals read the floor).
  bool grazing_box_end() const;
  /// A diagonal sees a flat face: against the round peer (or a post) both diagonals read
  /// near the floor baseline although the front sensor is pressed against it.
  bool facing_flat_face() const;
  bool any_peer(Status status) const;
  bool all_peers(Status status) const;
  bool lower_id_peer_active() const;
  /// WAITING robots we count, ourselves included when our own flag is WAITING (stale peers
  /// read INACTIVE and do not count).
  int waiting_votes() const;
  /// Our vote to publish: waiting_votes() while we are WAITING, else 0 (a robot that leaves
  /// WAITING releases its vote); always 0 with push_vote_k 0, where nobody reads it.
  int own_vote() const {
    return params_.push_vote_k > 0 && status_ == Status::kWaiting ? waiting_votes() : 0;
  }
  /// The push vote carries (we are WAITING): push_vote_k 0, every peer heard is WAITING; else
  /// k robots WAITING by our count, or a WAITING peer that counted k (it pushes already: join).
  bool push_vote_carried() const;
  /// What a push is timed and started on: this tick's D1, D2, Δ, or blind the last good ones.
  const BoxMeasure& push_measure() const { return senses_.blind ? decided : senses_.box; }

 private:
  const BehaviorParams& params_;
  int robot_id_;
  Senses senses_;
  const RedBlobConfig blob_config_;
  Camera* camera_ = nullptr;
  bool eye_read_ = false;  ///< blob() has read the camera this tick
  RedBlob blob_;
  std::uint32_t blob_seq_ = 0;  ///< the frame blob_ was scanned from
  double left_mps_ = 0.0;
  double right_mps_ = 0.0;
  Status status_ = Status::kInactive;
};

/// One state of the machine: it owns its memory, and the controller runs its entry on every
/// transition into it and its tick while it is current.
class State {
 public:
  virtual ~State() = default;
  /// The controller has already stopped the wheels and set INACTIVE.
  virtual void enter(StateContext& c, double now_s, bool resuming) = 0;
  virtual Next tick(StateContext& c, double now_s) = 0;
};

/// The front IR values when a wait began: a change means the box moved.
class IrBaseline {
 public:
  void save(const IrReadings& ir);
  bool moved(const IrReadings& ir, double threshold) const;

 private:
  std::array<int, 3> value_{};  ///< front-left, front, front-right
};

/// After a push: let the box stop, then wait for an Observer frame taken after that.
class PushSettle {
 public:
  void start(const StateContext& c, double now_s);
  /// Settle time over and a fresh valid Observer frame.
  bool settled(const StateContext& c, double now_s) const;
  /// No valid frame for observer_wait_s after settling.
  bool gave_up(const StateContext& c, double now_s) const;

 private:
  double end_s_ = 0.0;
  std::uint32_t end_seq_ = 0;
};

/// Creeping up to the box and squaring up to its face by turn pulses (REPOSITION, and ALIGN
/// between its pushes), with its own step so a state can square up inside one of its steps.
class SquareUp {
 public:
  enum class Result : std::uint8_t { kMoving, kDocked, kNotAFace };
  void reset() { step_ = Step::kDecide; }
  Result step(StateContext& c, double now_s);

 private:
  enum class Step : std::uint8_t { kDecide, kPulse, kPause };
  Step step_ = Step::kDecide;
  double deadline_s_ = 0.0;
};

/// Red (re)found: GO AROUND BOX when the Observer shows us on the wrong side, else APPROACH.
Next red_seen(const StateContext& c);

}  // namespace states
}  // namespace coop
