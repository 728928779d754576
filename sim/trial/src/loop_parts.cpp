#include "loop_parts.hpp"

#include "coop/trial/trial.hpp"
#include "coop/trial/trial_metrics.hpp"

namespace coop::trial {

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
                     const sim::render::CameraModel& camera, const TrialTrace& trace, double end_s,
                     const StopCheck& stop, std::uint32_t frames, int valid_frames) {
  rec.stop_reason = stop.reason;
  rec.sim_time_s = end_s;
  rec.observer_frames = static_cast<int>(frames);
  rec.observer_valid_fraction = frames ? static_cast<double>(valid_frames) / frames : 0.0;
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
