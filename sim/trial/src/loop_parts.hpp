// Pieces of the trial loop shared by the in-process trial (trial.cpp) and the wall-clock-paced
// trial with external robot processes (realtime_trial.cpp). Internal to coop_trial.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include "coop/observer/detector.hpp"
#include "coop/platform/types.hpp"
#include "coop/sim/geometry.hpp"
#include "coop/sim/render/camera_model.hpp"
#include "coop/sim/render/scene_renderer.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"
#include "coop/trial/placement.hpp"
#include "coop/trial/record.hpp"
#include "coop/trial/stop.hpp"

namespace coop::trial {

// Seed streams of one trial: each consumer gets its own, derived from the trial seed.
enum Stream : std::uint64_t {
  kPlacement = 0,
  kWorld = 1,
  kRender = 2,
  kFloor = 3,
  kLink = 4,
  kController = 16
};

// A periodic event on the physics step grid: due at steps round(n · physics_hz / rate_hz).
class StepSchedule {
 public:
  StepSchedule(double physics_hz, double rate_hz) : ratio_(physics_hz / rate_hz) {
    if (!(rate_hz > 0) || !(physics_hz > 0)) throw std::invalid_argument("rates must be positive");
  }
  bool due(std::uint64_t step) {
    if (static_cast<double>(step) + 1e-9 < next_) return false;
    ++count_;
    next_ = std::round(static_cast<double>(count_) * ratio_);
    return true;
  }

 private:
  double ratio_;
  double next_ = 0.0;
  std::uint64_t count_ = 0;
};

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Adds the host seconds of its scope to `total` (one of the loop's LoopTimes fields).
class ScopedTimer {
 public:
  explicit ScopedTimer(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { total_ += seconds_since(start_); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

inline std::uint64_t mix_hash(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  return h;
}

inline TraceSample sample_of(const sim::Scenario& sc, const sim::WorldSnapshot& snap,
                             const ObserverPoints& pts) {
  TraceSample s;
  s.time_s = snap.time_s;
  s.marker_a = pts.marker_a;
  s.marker_b = pts.marker_b;
  s.goal = pts.goal;
  s.box = snap.box.pose;
  const auto m = sim::marker_centres(sc.box, snap.box.pose);
  s.markers = {sim::Vec2{m[0].x, m[0].y}, sim::Vec2{m[1].x, m[1].y}};
  s.goal_truth = sim::Vec2{snap.goal.x, snap.goal.y};
  for (const sim::RobotSnapshot& r : snap.robots) s.robots.push_back(r.pose);
  return s;
}

/// A trial's seed, its drawn placement and the scenario with the placement (and its floor)
/// applied: what both trial runners start from.
struct PlacedTrial {
  std::uint64_t seed = 0;
  Placement placement;
  sim::Scenario scenario;
};
/// Throws PlacementError when no placement can be drawn.
PlacedTrial place_trial(const sim::Scenario& scenario, int trial,
                        std::optional<std::uint64_t> base_seed);

/// After a physics step: the stop conditions on `snapshot` (and the last frame's points, if
/// any) into `stop`; true when the trial is over, by a stop condition or the time limit.
bool trial_over(const sim::Scenario& placed, const sim::WorldSnapshot& snapshot,
                const ObserverPoints* latest, StopCheck& stop);

/// The record's fields known before the trial runs: which trial, its seed and placement, sizes.
/// `scenario` is the file as loaded, `placed` the scenario with the placement applied.
void fill_record_start(TrialRecord& rec, const sim::Scenario& scenario, const sim::Scenario& placed,
                       int trial, std::uint64_t seed, const Placement& placement);

/// What the Observer's frames showed over a trial: frames with all three points, frames with both
/// box markers, and the longest run without both (seconds, from the first frame that missed one
/// to the next that had both, or to the end).
class FrameTally {
 public:
  void add(double time_s, const ObserverPoints& pts) {
    ++frames_;
    if (pts.marker_a.valid && pts.marker_b.valid && pts.goal.valid) ++all_valid_;
    if (pts.marker_a.valid && pts.marker_b.valid) {
      ++markers_valid_;
      invalid_since_s_ = -1;
      return;
    }
    if (invalid_since_s_ < 0) invalid_since_s_ = time_s;
    longest_invalid_s_ = std::max(longest_invalid_s_, time_s - invalid_since_s_);
  }
  int frames() const { return frames_; }
  double all_valid_fraction() const { return fraction(all_valid_); }
  double markers_valid_fraction() const { return fraction(markers_valid_); }
  double longest_invalid_s() const { return longest_invalid_s_; }

 private:
  double fraction(int n) const { return frames_ ? static_cast<double>(n) / frames_ : 0.0; }
  int frames_ = 0, all_valid_ = 0, markers_valid_ = 0;
  double invalid_since_s_ = -1, longest_invalid_s_ = 0;
};

/// What a trial keeps of each Observer frame: the trace sample, the tally, the trajectory hash.
struct FrameLog {
  TrialTrace trace;
  FrameTally tally;
  std::uint64_t hash = 0;  ///< the world's state hash at every frame, mixed
  /// A frame of `snapshot` that showed `points`; `state_hash` is the world's at that instant.
  void add(const sim::Scenario& placed, const sim::WorldSnapshot& snapshot,
           const ObserverPoints& points, std::uint64_t state_hash) {
    trace.samples.push_back(sample_of(placed, snapshot, points));
    tally.add(snapshot.time_s, points);
    hash = mix_hash(hash, state_hash);
  }
};

/// The record's fields known at the end (not the outcome): stop reason, times, Observer frame
/// counts, how far the box moved and turned from `start_box`, and the metrics from the trace.
void fill_record_end(TrialRecord& rec, const sim::Scenario& placed,
                     const sim::render::CameraModel& camera, const TrialTrace& trace,
                     const sim::WorldSnapshot& end, const sim::Pose2& start_box,
                     const StopCheck& stop, const FrameTally& frames);

}  // namespace coop::trial
