#include "loop_parts.hpp"

#include "coop/platform/math.hpp"
#include "coop/trial/rng.hpp"
#include "coop/trial/trial.hpp"
#include "coop/trial/trial_metrics.hpp"

namespace coop::trial {

PlacedTrial place_trial(const sim::Scenario& scenario, int trial,
                        std::optional<std::uint64_t> base_seed) {
  PlacedTrial p;
  p.seed = trial_seed(base_seed.value_or(scenario.experiment.seed), trial);
  p.placement = draw_placement(scenario, derive_seed(p.seed, kPlacement));
  p.scenario = apply_placement(scenario, p.placement);
  p.scenario.floor = draw_floor(p.scenario, p.placement, derive_seed(p.seed, kFloor));
  return p;
}

bool trial_over(const sim::Scenario& sc, const sim::WorldSnapshot& snap,
                const ObserverPoints* latest, StopCheck& stop) {
  stop = check_stop(sc, snap, latest);
  if (stop.stop) return true;
  if (snap.time_s >= sc.experiment.time_limit_s) {
    stop.reason = "time limit";
    return true;
  }
  return false;
}

void fill_record_start(TrialRecord& rec, const sim::Scenario& scenario, const sim::Scenario& placed,
                       int trial, std::uint64_t seed, const Placement& placement) {
  rec.scenario = scenario_label(scenario);
  rec.scenario_file = scenario.source_file;
  rec.trial = trial;
  rec.seed = seed;
  rec.placement_attempts = placement.attempts;
  rec.start_box = placement.box;
  rec.start_goal = placement.goal;
  rec.arena_size = sim::Vec2{placed.arena.width_m, placed.arena.length_m};
  rec.box_size = sim::Vec2{placed.box.length_m, placed.box.width_m};
  rec.goal_size = sim::Vec2{placed.goal.size_x_m, placed.goal.size_y_m};
}

void fill_record_end(TrialRecord& rec, const sim::Scenario& sc,
                     const sim::render::CameraModel& camera, const TrialTrace& trace,
                     const sim::WorldSnapshot& end, const sim::Pose2& start_box,
                     const StopCheck& stop, const FrameTally& frames) {
  const double end_s = end.time_s;
  rec.stop_reason = stop.reason;
  rec.sim_time_s = end_s;
  rec.observer_frames = frames.frames();
  rec.observer_valid_fraction = frames.all_valid_fraction();
  rec.markers_valid_fraction = frames.markers_valid_fraction();
  rec.longest_markers_invalid_s = frames.longest_invalid_s();
  rec.box_moved_m = std::hypot(end.box.pose.x - start_box.x, end.box.pose.y - start_box.y);
  rec.box_turned_deg =
      std::abs(std::remainder(end.box.pose.theta - start_box.theta, 2 * coop::kPi)) * 180 /
      coop::kPi;
  const TrialMetrics metrics = compute_trial_metrics(sc, camera, trace, end_s, stop.stop);
  rec.observer = metrics.observer;
  rec.truth = metrics.truth;
  if (sc.experiment.stop.kind == sim::StopKind::kRobotDocked) {
    // Exp E is about finding the box, which does not move: only the completion time counts.
    rec.observer = rec.truth = MetricSet{};
    rec.observer.completion_time_s = rec.truth.completion_time_s = metrics.truth.completion_time_s;
  }
}

}  // namespace coop::trial
