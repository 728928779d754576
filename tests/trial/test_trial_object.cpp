// The Trial object: stepped halfway, its state is the uninterrupted trial's at that instant;
// finished, its record, trace and hash are run_trial's for the same seed (wall time aside).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/record.hpp"
#include "coop/trial/trial.hpp"
#include "temp_dir.hpp"
#include "trial_context.hpp"

namespace coop::trial {
namespace {

using test_support::trial_render_context;

// Exp A with its docked robots: within 20 s they square up and push.
sim::Scenario short_a(const std::vector<sim::Override>& extra = {}) {
  std::vector<sim::Override> o = {{"experiment.time_limit_s", "20"}};
  o.insert(o.end(), extra.begin(), extra.end());
  return sim::load_scenario("scenarios/exp_a.yaml", o);
}

TrialOptions trial_one() {
  TrialOptions opt;
  opt.trial = 1;
  return opt;
}

std::string record_json(TrialRecord r) {
  r.wall_time_s = 0;  // the one field allowed to differ
  return record_to_json(r);
}

std::string trace_bytes(const TrialTrace& trace, const test_support::TempDir& dir,
                        const std::string& name) {
  const std::string path = (dir / name).string();
  write_trace_csv(trace, path);
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Robot `id`'s state at `time_s` by the uninterrupted trial's transition log.
BehaviorState state_at(const TrialOutput& out, int id, double time_s) {
  BehaviorState s = BehaviorState::kSearch;
  for (const RobotTransition& t : out.transitions)
    if (t.robot_id == id && t.transition.time_s <= time_s) s = t.transition.to;
  return s;
}

TEST(TrialObject, SteppedHalfwayThenFinishedGivesTheUninterruptedTrial) {
  const sim::Scenario sc = short_a();
  const TrialOutput whole = run_trial(sc, trial_one(), trial_render_context());
  ASSERT_GT(whole.physics_steps, 100u);

  Trial trial(sc, trial_one(), trial_render_context());
  const std::uint64_t half = whole.physics_steps / 2;
  for (std::uint64_t k = 0; k < half; ++k) ASSERT_TRUE(trial.step()) << "over at step " << k;
  EXPECT_FALSE(trial.over());

  // Time: one physics step per step().
  const double dt = 1.0 / trial.placed_scenario().timing.physics_hz;
  EXPECT_NEAR(trial.time_s(), static_cast<double>(half) * dt, 1e-9);
  // The box has been pushed from where the placement put it.
  const sim::WorldSnapshot now = trial.snapshot();
  const sim::Pose2 start = trial.placed_scenario().box.pose;
  EXPECT_GT(std::hypot(now.box.pose.x - start.x, now.box.pose.y - start.y), 0.01);
  // Every controller is where the whole trial's log says it was at this instant, and has left
  // its initial state.
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    SCOPED_TRACE("robot " + std::to_string(i));
    const Controller& c = trial.controller(i);
    EXPECT_EQ(c.state(), state_at(whole, sc.robots[i].id, trial.time_s() - 1e-9));
    EXPECT_GT(c.transitions().size(), 1u);
  }

  trial.run();
  EXPECT_TRUE(trial.over());
  EXPECT_FALSE(trial.step());  // nothing more happens
  const TrialOutput out = trial.finish();
  EXPECT_EQ(record_json(out.record), record_json(whole.record));
  EXPECT_EQ(out.trajectory_hash, whole.trajectory_hash);
  EXPECT_EQ(out.physics_steps, whole.physics_steps);
  EXPECT_EQ(out.transitions.size(), whole.transitions.size());
  EXPECT_EQ(out.eye_frames, whole.eye_frames);
  const test_support::TempDir dir;
  EXPECT_EQ(trace_bytes(out.trace, dir, "stepped.csv"), trace_bytes(whole.trace, dir, "whole.csv"));
  EXPECT_THROW(trial.finish(), std::logic_error);
}

// An eye frame is drawn only when a controller state reads it (pressed against the box, pushing,
// nobody looks): the trial must be the one where every due frame was drawn (A: pushes and
// backoffs; D: approaches too; E: one robot approaching and going around the box).
TEST(TrialObject, EyeFramesDrawnOnReadGiveTheEagerTrial) {
  for (const char* file :
       {"scenarios/exp_a.yaml", "scenarios/exp_d.yaml", "scenarios/exp_e.yaml"}) {
    SCOPED_TRACE(file);
    const sim::Scenario sc = sim::load_scenario(file, {{"experiment.time_limit_s", "40"}});
    TrialOptions eager_opt = trial_one();
    eager_opt.eager_eyes = true;
    const TrialOutput eager = run_trial(sc, eager_opt, trial_render_context());
    const TrialOutput lazy = run_trial(sc, trial_one(), trial_render_context());
    EXPECT_EQ(record_json(lazy.record), record_json(eager.record));
    EXPECT_EQ(lazy.trajectory_hash, eager.trajectory_hash);
    ASSERT_EQ(lazy.transitions.size(), eager.transitions.size());
    for (std::size_t k = 0; k < lazy.transitions.size(); ++k) {
      EXPECT_EQ(lazy.transitions[k].transition.time_s, eager.transitions[k].transition.time_s);
      EXPECT_EQ(lazy.transitions[k].transition.to, eager.transitions[k].transition.to);
    }
    const test_support::TempDir dir;
    EXPECT_EQ(trace_bytes(lazy.trace, dir, "lazy.csv"), trace_bytes(eager.trace, dir, "eager.csv"));
    // The same frames fell due; the lazy trial drew fewer of them, the eager one all.
    EXPECT_EQ(lazy.eye_frames, eager.eye_frames);
    EXPECT_EQ(eager.eye_frames_drawn, eager.eye_frames);
    EXPECT_GT(lazy.eye_frames_drawn, 0);
    EXPECT_LT(lazy.eye_frames_drawn, eager.eye_frames);
  }
}

TEST(TrialObject, FinishedEarlyIsATimeoutAtThatInstant) {
  const sim::Scenario sc = short_a({{"observer.mode", "projected"}, {"eye.mode", "projected"}});
  Trial trial(sc, trial_one(), trial_render_context());
  for (int k = 0; k < 300; ++k) ASSERT_TRUE(trial.step());
  const double t = trial.time_s();
  const TrialOutput out = trial.finish();
  EXPECT_EQ(out.record.outcome, Outcome::kTimeout);
  EXPECT_DOUBLE_EQ(out.record.sim_time_s, t);
  EXPECT_EQ(out.physics_steps, 300u);
}

// Media are for people: asking for them writes the files and changes nothing of the record.
TEST(TrialObject, MediaWriteTheirFilesAndLeaveTheRecordAlone) {
  const sim::Scenario sc = short_a({{"experiment.time_limit_s", "6"},
                                    {"observer.mode", "projected"},
                                    {"eye.mode", "projected"}});
  const TrialOutput plain = run_trial(sc, trial_one(), trial_render_context());
  const test_support::TempDir dir;
  TrialOptions opt = trial_one();
  opt.media_stem = (dir / "media" / "trial_1").string();
  opt.timelapse = opt.overlay = true;
  opt.timelapse_interval_s = 2.0;
  const TrialOutput media = run_trial(sc, opt, trial_render_context());
  ASSERT_EQ(media.media_files.size(), 2u);
  for (const std::string& f : media.media_files) EXPECT_GT(std::filesystem::file_size(f), 0u) << f;
  EXPECT_EQ(record_json(media.record), record_json(plain.record));
  EXPECT_EQ(media.trajectory_hash, plain.trajectory_hash);
}

}  // namespace
}  // namespace coop::trial
