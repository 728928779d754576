// The controller's frame: sensing, transitions, time accounting, status publishing, and the
// questions states ask of a tick's readings. The states are in controller_states.cpp and
// controller_navigation.cpp.
#include "coop/behaviors/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "states.hpp"

namespace coop {
namespace {

void forget_positions(ObserverPoints& p) {
  p.marker_a.valid = p.marker_b.valid = p.goal.valid = false;
  p.robots.clear();
}

}  // namespace

const char* to_string(BehaviorState state) {
  switch (state) {
    case BehaviorState::kSearch:
      return "SEARCH";
    case BehaviorState::kApproach:
      return "APPROACH OBJECT";
    case BehaviorState::kReposition:
      return "REPOSITION";
    case BehaviorState::kReadyToPush:
      return "READY TO PUSH";
    case BehaviorState::kAlignBox:
      return "ALIGN BOX";
    case BehaviorState::kCooperativePush:
      return "COOPERATIVE PUSH";
    case BehaviorState::kBackoff:
      return "BACKOFF";
    case BehaviorState::kGoAround:
      return "GO AROUND BOX";
    case BehaviorState::kJerk:
      return "JERK";
    case BehaviorState::kStopped:
      return "STOPPED";
  }
  return "?";
}

const char* to_string(Status status) {
  switch (status) {
    case Status::kInactive:
      return "INACTIVE";
    case Status::kWaiting:
      return "WAITING";
    case Status::kActive:
      return "ACTIVE";
  }
  return "?";
}

struct Controller::Impl {
  Impl(const BehaviorParams& p, int id, std::uint64_t seed, BehaviorState initial)
      : params(p),
        robot_id(id),
        context(params, id),
        search(seed),
        stopped(initial),
        state(initial),
        time_in_state_s(kBehaviorStateCount, 0.0) {}
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void tick(double now_s, Robot& robot);
  void sense(double now_s, Robot& robot);
  void expire_stale_peers(double now_s, std::vector<PeerStatus>& peers);
  void update_blind(double now_s);
  bool runs_blind(BehaviorState s) const;
  void enter(BehaviorState next, const char* stimulus, double now_s, bool resuming = false);
  states::State& logic(BehaviorState s);

  const BehaviorParams params;  // before `context`, which refers to it
  const int robot_id;
  states::StateContext context;

  states::Search search;
  states::Approach approach;
  states::Reposition reposition;
  states::ReadyToPush ready;
  states::AlignBox align;
  states::CooperativePush cooperative;
  states::Backoff backoff;
  states::GoAround go_around;
  states::Jerk jerk;
  states::Stopped stopped;

  BehaviorState state;
  std::vector<Transition> transitions;
  std::vector<double> time_in_state_s;
  bool ticked = false;
  double last_tick_s = 0.0;

  std::vector<int> stale_peers;  ///< ids whose flag is stale now
  int peer_flags_expired = 0;
  double observer_lost_s = -1.0;  ///< first tick without fresh Observer points (−1: fresh)
};

Controller::Controller(const BehaviorParams& params, int robot_id, std::uint64_t seed,
                       BehaviorState initial)
    : impl_(new Impl(params, robot_id, seed, initial)) {}
Controller::~Controller() = default;
Controller::Controller(Controller&&) noexcept = default;
Controller& Controller::operator=(Controller&&) noexcept = default;

BehaviorState Controller::state() const {
  return impl_->state;
}
Status Controller::status() const {
  return impl_->context.status();
}
const std::vector<Transition>& Controller::transitions() const {
  return impl_->transitions;
}
const std::vector<double>& Controller::time_in_state_s() const {
  return impl_->time_in_state_s;
}
const BoxMeasure& Controller::last_measure() const {
  return impl_->context.senses().measure;
}
double Controller::last_push_duration_s() const {
  return impl_->cooperative.last_push_s();
}
const RedBlob& Controller::last_blob() const {
  return impl_->context.last_blob();
}
int Controller::backoff_streak() const {
  return impl_->context.backoff_streak;
}
double Controller::search_heading_image_rad() const {
  return impl_->search.heading_image_rad();
}
bool Controller::search_heading_known() const {
  return impl_->search.heading_known();
}
double Controller::command_left_mps() const {
  return impl_->context.left_mps();
}
double Controller::command_right_mps() const {
  return impl_->context.right_mps();
}
int Controller::pushes() const {
  return impl_->context.pushes;
}
int Controller::peer_flags_expired() const {
  return impl_->peer_flags_expired;
}

void Controller::tick(double now_s, Robot& robot) {
  impl_->tick(now_s, robot);
}

void Controller::Impl::tick(double now_s, Robot& robot) {
  if (ticked) {
    time_in_state_s[static_cast<int>(state)] += std::max(0.0, now_s - last_tick_s);
  } else {
    // The first tick runs the initial state's entry, so it starts with its deadlines set.
    ticked = true;
    const BehaviorState initial = state;
    sense(now_s, robot);
    enter(initial, "start", now_s);
    transitions.clear();
  }
  last_tick_s = now_s;
  sense(now_s, robot);
  update_blind(now_s);

  const states::Senses& s = context.senses();
  if (!s.observer_fresh && state != BehaviorState::kStopped && !(s.blind && runs_blind(state))) {
    stopped.interrupt(state);
    enter(BehaviorState::kStopped, "observer stale", now_s);
  } else if (state == BehaviorState::kStopped && s.blind && runs_blind(stopped.resume_state())) {
    enter(stopped.resume_state(), "observer lost: the peer waits to push", now_s, true);
  } else {
    const states::Next next = logic(state).tick(context, now_s);
    if (next.go) enter(next.state, next.stimulus, now_s, next.resuming);
  }

  if (robot.wheels) robot.wheels->set_speeds(context.left_mps(), context.right_mps());
  if (robot.peers) robot.peers->publish(context.status(), context.own_vote());
}

void Controller::Impl::sense(double now_s, Robot& robot) {
  states::Senses& s = context.senses_to_fill();
  if (robot.observer) {
    s.points = robot.observer->latest();
  } else {
    s.points = ObserverPoints{};
  }
  s.observer_fresh = s.points.seq != 0 && now_s - s.points.stamp_s <= params.observer_max_age_s;
  // With a fallback, states tick on stale points: those say nothing about now, so forget them.
  if (!s.observer_fresh && params.observer_fallback != 0) forget_positions(s.points);
  s.box = measure_box(s.points);
  if (s.box.valid) s.measure = s.box;
  s.self = find_robot_point(s.points, robot_id);

  if (robot.ir) s.ir = robot.ir->read();

  context.look_through(robot.camera);

  s.peers.clear();
  if (robot.peers) {
    for (const PeerStatus& p : robot.peers->peers()) {
      if (p.robot_id != robot_id) s.peers.push_back(p);
    }
  }
  expire_stale_peers(now_s, s.peers);
}

// The Observer lost: carry on blind (observer_fallback 1) from a last good measure, for at most
// observer_fallback_max_s; fresh points end it.
void Controller::Impl::update_blind(double now_s) {
  states::Senses& s = context.senses_to_fill();
  if (s.observer_fresh) {
    observer_lost_s = -1.0;
    s.blind = false;
    return;
  }
  if (observer_lost_s < 0.0) observer_lost_s = now_s;
  s.blind = params.observer_fallback == 1 && context.decided.valid &&
            now_s - observer_lost_s <= params.observer_fallback_max_s;
}

// What a robot can do on its own eye and IR: find red, approach, dock, back off, jerk, and push
// with its peer on the last good Δ decision, its own or a WAITING peer's (the two robots read
// the box at different instants: the one that waits decided on the later frame, or both would be
// aligning). ALIGN BOX on its own, GO AROUND BOX and a Δ above Δτ need the Observer: they stop.
bool Controller::Impl::runs_blind(BehaviorState s) const {
  switch (s) {
    case BehaviorState::kGoAround:
    case BehaviorState::kStopped:
      return false;
    case BehaviorState::kAlignBox:
      return context.any_peer(Status::kWaiting);
    case BehaviorState::kReadyToPush:
      return context.decided.delta_px <= params.d1d2_threshold_px ||
             context.any_peer(Status::kWaiting);
    default:
      return true;
  }
}

void Controller::Impl::expire_stale_peers(double now_s, std::vector<PeerStatus>& peers) {
  for (PeerStatus& p : peers) {
    const auto known = std::find(stale_peers.begin(), stale_peers.end(), p.robot_id);
    if (now_s - p.stamp_s <= params.peer_max_age_s) {
      if (known != stale_peers.end()) stale_peers.erase(known);
      continue;
    }
    p.status = Status::kInactive;
    p.votes = 0;
    if (known == stale_peers.end()) {
      stale_peers.push_back(p.robot_id);
      ++peer_flags_expired;
    }
  }
}

void Controller::Impl::enter(BehaviorState next, const char* stimulus, double now_s,
                             bool resuming) {
  transitions.push_back(Transition{now_s, state, next, stimulus});
  state = next;
  context.set_status(Status::kInactive);
  context.drive(0.0, 0.0);
  logic(next).enter(context, now_s, resuming);
}

states::State& Controller::Impl::logic(BehaviorState s) {
  switch (s) {
    case BehaviorState::kSearch:
      return search;
    case BehaviorState::kApproach:
      return approach;
    case BehaviorState::kReposition:
      return reposition;
    case BehaviorState::kReadyToPush:
      return ready;
    case BehaviorState::kAlignBox:
      return align;
    case BehaviorState::kCooperativePush:
      return cooperative;
    case BehaviorState::kBackoff:
      return backoff;
    case BehaviorState::kGoAround:
      return go_around;
    case BehaviorState::kJerk:
      return jerk;
    case BehaviorState::kStopped:
      return stopped;
  }
  return stopped;
}

namespace states {

double StateContext::spin(double ccw_rad) {
  const double omega = 2.0 * params_.turn_speed_mps / params_.wheel_base_m;  // rad/s in place
  const double duration = omega > 0.0 ? std::fabs(ccw_rad) / omega : 0.0;
  const double v = ccw_rad >= 0.0 ? params_.turn_speed_mps : -params_.turn_speed_mps;
  drive(-v, v);
  return duration;
}

const RedBlob& StateContext::blob() {
  if (eye_read_) return blob_;
  eye_read_ = true;
  if (camera_ == nullptr) {
    blob_ = RedBlob{};
    blob_.dark = true;
    return blob_;
  }
  const ImageRgb& frame = camera_->latest();
  // One scan per new frame: the control rate may exceed the eye's frame rate.
  if (frame.seq != blob_seq_ || frame.seq == 0) {
    blob_ = detect_red_blob(frame, blob_config_);
    blob_seq_ = frame.seq;
  }
  return blob_;
}

int StateContext::ir_front() const {
  return senses_.ir.value[IrReadings::kFront];
}

int StateContext::ir_front_max() const {
  const IrReadings& ir = senses_.ir;
  return std::max<int>(ir.value[IrReadings::kFront], std::max(ir.value[IrReadings::kFrontLeft],
                                                              ir.value[IrReadings::kFrontRight]));
}

int StateContext::ir_diff() const {
  return static_cast<int>(senses_.ir.value[IrReadings::kFrontLeft]) -
         static_cast<int>(senses_.ir.value[IrReadings::kFrontRight]);
}

bool StateContext::facing_flat_face() const {
  const IrReadings& ir = senses_.ir;
  return std::max(ir.value[IrReadings::kFrontLeft], ir.value[IrReadings::kFrontRight]) >=
         params_.ir_face_min_diagonal;
}

bool StateContext::grazing_box_end() const {
  const int left = senses_.ir.value[IrReadings::kFrontLeft];
  const int right = senses_.ir.value[IrReadings::kFrontRight];
  return std::max(left, right) >= params_.ir_edge_level &&
         std::min(left, right) < params_.ir_edge_level;
}

bool StateContext::docked(double slack) const {
  if (ir_front() <= params_.max_ir_threshold - slack) return false;
  if (!facing_flat_face()) return false;
  if (std::abs(ir_diff()) <= params_.ir_diff_threshold + slack) return true;
  // A diagonal that sees only the floor looks past the box's end: square-up by the diagonals
  // is impossible there, and the front sensor says we are at the box.
  // A high other diagonal means the robot is turned toward it: not square, keep squaring.
  const int left = senses_.ir.value[IrReadings::kFrontLeft];
  const int right = senses_.ir.value[IrReadings::kFrontRight];
  return std::min(left, right) < params_.ir_edge_level &&
         std::max(left, right) <= params_.ir_edge_max_diagonal + slack;
}

bool StateContext::any_peer(Status status) const {
  for (const PeerStatus& p : senses_.peers) {
    if (p.status == status) return true;
  }
  return false;
}

bool StateContext::all_peers(Status status) const {
  for (const PeerStatus& p : senses_.peers) {
    if (p.status != status) return false;
  }
  return true;
}

int StateContext::waiting_votes() const {
  int votes = status_ == Status::kWaiting ? 1 : 0;
  for (const PeerStatus& p : senses_.peers) {
    if (p.status == Status::kWaiting) ++votes;
  }
  return votes;
}

bool StateContext::push_vote_carried() const {
  const int k = params_.push_vote_k;
  if (k == 0) return all_peers(Status::kWaiting);
  if (waiting_votes() >= k) return true;
  for (const PeerStatus& p : senses_.peers) {
    if (p.status == Status::kWaiting && p.votes >= k) return true;
  }
  return false;
}

bool StateContext::lower_id_peer_active() const {
  for (const PeerStatus& p : senses_.peers) {
    if (p.status == Status::kActive && p.robot_id < robot_id_) return true;
  }
  return false;
}

}  // namespace states
}  // namespace coop
