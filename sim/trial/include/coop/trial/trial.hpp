// The closed loop of one trial: physics at timing.physics_hz, one Controller per robot ticked at
// timing.control_hz with the simulated time, robot eyes rendered at eye.rate_hz, the Observer's
// frames rendered at observer.rate_hz, run through the real pipeline and written to the board
// the robots read; stop conditions; per-frame records for the metrics.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coop/behaviors/controller.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"
#include "coop/trial/placement.hpp"
#include "coop/trial/record.hpp"
#include "coop/trial/shared_render_context.hpp"

namespace coop::trial {

/// Controllers of docked robots (experiments A–D) start here: REPOSITION creeps the last
/// millimetres to contact and squares up, then hands over to READY TO PUSH.
constexpr BehaviorState kDockedInitialState = BehaviorState::kReposition;

/// Exp E's "docked on the correct side": within kDockedGapM of the box's long face (as close as
/// REPOSITION brings a robot before READY TO PUSH: front IR above MAX_IR_THRESHOLD), centre
/// beside that face (not past an end), on the side away from the goal, heading within this angle
/// of the box normal.
constexpr double kDockedFacingToleranceRad = 0.5236;  // 30°
constexpr double kDockedGapM = 0.04;

struct TrialOptions {
  int trial = 0;                           ///< trial index; the trial seed is base + index
  std::optional<std::uint64_t> base_seed;  ///< default: the scenario's experiment.seed
  /// Media for people; each is written to `media_stem` + suffix when set and the stem is
  /// non-empty: "_video.avi" (Observer view), "_timelapse.png", "_overlay.png" (last frame's
  /// detections; with video, the video shows the overlay too).
  std::string media_stem;
  bool video = false;
  bool timelapse = false;
  bool overlay = false;
  double timelapse_interval_s = 10.0;  ///< simulated seconds between time-lapse frames
  /// Draw every eye frame when it falls due, read or not (the eager reference the default, lazy
  /// camera must equal byte for byte; for tests).
  bool eager_eyes = false;
  /// Called now and then with the simulated time (for progress); may be empty.
  std::function<void(double sim_time_s)> progress;
};

/// Host seconds spent in each part of the loop (for the benchmark and `coop run`).
struct LoopTimes {
  double overhead_render_s = 0;  ///< Observer frames: GL, lens remap, noise
  double detect_s = 0;           ///< Observer pipeline
  double eye_render_s = 0;       ///< robot eyes
  double control_s = 0;          ///< controller ticks, excluding their eye renders
  /// The rest, from the first step() until the trial was over: world steps, stop checks,
  /// bookkeeping (and whatever a caller does between steps).
  double physics_s = 0;
};

struct TrialOutput {
  TrialRecord record;
  TrialTrace trace;
  std::vector<RobotTransition> transitions;
  std::vector<std::string> media_files;  ///< what was written
  std::uint64_t trajectory_hash = 0;     ///< hash of the world state at every Observer frame
  std::uint64_t physics_steps = 0;
  int eye_frames = 0;        ///< eye frames due, all robots (each one a controller could read)
  int eye_frames_drawn = 0;  ///< of those, the frames drawn: the ones a controller read
  LoopTimes times;
};

/// The seed of trial `index` with base seed `base` (the documented rule: base + index).
inline std::uint64_t trial_seed(std::uint64_t base, int index) {
  return base + static_cast<std::uint64_t>(index);
}

/// The name a scenario's records carry: experiment.name, else the file's stem.
std::string scenario_label(const sim::Scenario& scenario);

/// One trial, stepped by the caller: the constructor places the objects and wires world,
/// cameras, links and controllers; step() advances one physics tick (with the Observer frame and
/// the controller tick that fall due on it); finish() takes the final frame and returns record,
/// trace and media. Stepping it to the end gives the bytes run_trial gives for the same seed.
/// A placement that cannot be drawn throws PlacementError; anything else a trial throws
/// propagates (the caller records it as an error).
class Trial {
 public:
  /// `scenario` and `context` must outlive the trial; the context is created only if the trial
  /// draws (pixel sensing or media).
  Trial(const sim::Scenario& scenario, const TrialOptions& options, SharedRenderContext& context);
  ~Trial();
  Trial(const Trial&) = delete;
  Trial& operator=(const Trial&) = delete;

  /// One physics step; false once the trial is over (a stop condition held or the time limit
  /// came), after which it does nothing.
  bool step();
  /// Steps until the trial is over.
  void run();
  bool over() const;
  /// Simulated seconds since the start.
  double time_s() const;
  /// The world now (ground truth).
  sim::WorldSnapshot snapshot() const;
  /// The scenario with this trial's placement applied.
  const sim::Scenario& placed_scenario() const;
  /// Robot `index`'s controller (scenario order).
  const Controller& controller(std::size_t index) const;
  /// The final frame, metrics, behaviour statistics and media; once (throws std::logic_error
  /// after). Finishing a trial that is not over ends it early, as a timeout.
  TrialOutput finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs one trial to its end: Trial's constructor, step() until over, finish().
TrialOutput run_trial(const sim::Scenario& scenario, const TrialOptions& options,
                      SharedRenderContext& context);

/// Writes record (JSON, one line), trace and transitions as `stem` + ".json", "_trace.csv",
/// "_transitions.csv"; creates the folder. Returns the paths.
std::vector<std::string> save_trial(const TrialOutput& output, const std::string& stem);

/// Where a trial's files go inside a results folder: DIR/trials/<scenario>/trial_<K>.
std::string trial_stem(const std::string& results_dir, const std::string& scenario_label,
                       int trial);

}  // namespace coop::trial
