// `coop run`: one trial, its files, and a short report.
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "campaign.hpp"
#include "cli.hpp"
#include "coop/trial/trial.hpp"
#include "coop_tool.hpp"

namespace coop::cli {
namespace {

std::string fmt(double v, const char* unit, int decimals = 2) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f%s", decimals, v, unit);
  return buf;
}

// SIGINT/SIGTERM end a trial at once with 130: its record is written atomically last, so the
// folder holds the whole record or none (a resumed batch runs the trial again).
extern "C" void exit_interrupted(int) {
  _exit(tool::kExitInterrupted);
}

void stop_on_signals() {
  struct sigaction sa {};
  sa.sa_handler = exit_interrupted;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// A worker whose batch died (SIGKILL gives it no chance to stop them) stops too, rather than
// run its trial beside the resumed batch's. The batch names itself in COOP_BATCH_PID: if it is
// already gone before the death signal was armed, the worker's parent is someone else.
void stop_with_batch() {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  const char* batch = std::getenv("COOP_BATCH_PID");
  if (batch && std::atol(batch) != static_cast<long>(getppid())) _exit(tool::kExitInterrupted);
}

}  // namespace

// A trial that could not run still leaves a record, so a batch never loses it.
void save_error_record(const sim::Scenario& sc, const RunOptions& o, const std::string& what) {
  trial::TrialOutput out;
  out.record.scenario = trial::scenario_label(sc);
  out.record.scenario_file = sc.source_file;
  out.record.trial = o.trial;
  out.record.seed = trial::trial_seed(o.common.seed.value_or(sc.experiment.seed), o.trial);
  out.record.outcome = trial::Outcome::kError;
  out.record.stop_reason = what;
  out.record.scenario_hash = scenario_hash(o.common.scenarios.front(), o.common.override_texts);
  out.record.version = COOP_VERSION;
  trial::save_trial(out, trial::trial_stem(o.common.out_dir, out.record.scenario, o.trial));
}

void print_metrics(const char* source, const trial::MetricSet& m) {
  std::printf("  %-9s time %s  PE %s  AD %s  CAD %s  final distance %s\n", source,
              fmt(m.completion_time_s, " s").c_str(), fmt(m.path_efficiency, "", 4).c_str(),
              fmt(m.angular_displacement_deg, "°").c_str(), fmt(m.cumulative_ad_deg, "°").c_str(),
              fmt(m.final_distance_mm, " mm", 1).c_str());
}

int cmd_run(const RunOptions& o) {
  if (o.robots_external) return cmd_run_external(o);
  if (o.worker) stop_with_batch();
  const sim::Scenario sc = load(o.common.scenarios.front(), o.common.overrides);
  check_trial_seeds(o.common.seed.value_or(sc.experiment.seed), o.trial, sc.source_file);
  // Fault injection for the batch's crash handling (tests/integration): a worker dies hard.
  if (const char* k = std::getenv("COOP_WORKER_ABORT_TRIAL");
      o.worker && k && std::atoi(k) == o.trial)
    std::abort();
  stop_on_signals();
  const std::string label = trial::scenario_label(sc);
  const std::string stem = trial::trial_stem(o.common.out_dir, label, o.trial);
  if (!o.worker && std::filesystem::exists(stem + ".json"))
    std::fprintf(stderr, "coop: replacing the earlier record %s.json\n", stem.c_str());
  trial::TrialOptions topt;
  topt.trial = o.trial;
  topt.base_seed = o.common.seed;
  topt.video = o.video;
  topt.timelapse = o.timelapse;
  topt.overlay = o.overlay;
  if (o.video || o.timelapse || o.overlay) {
    // Workers put pictures beside the batch's plots; a single run beside its records.
    const std::filesystem::path dir = o.worker ? std::filesystem::path(o.common.out_dir) / "plots"
                                               : std::filesystem::path(o.common.out_dir);
    topt.media_stem =
        (dir / (trial::safe_file_name(label) + "_trial_" + std::to_string(o.trial))).string();
  }
  trial::TrialOutput out;
  try {
    trial::SharedRenderContext gl;  // this process's one trial draws with it
    out = trial::run_trial(sc, topt, gl);
  } catch (const std::exception& e) {
    save_error_record(sc, o, e.what());
    throw;
  }
  out.record.scenario_hash = scenario_hash(o.common.scenarios.front(), o.common.override_texts);
  out.record.version = COOP_VERSION;
  const std::vector<std::string> files = trial::save_trial(out, stem);
  const int rc = out.record.outcome == trial::Outcome::kSuccess ? tool::kExitOk : tool::kExitFailed;
  if (o.quiet) return rc;
  const trial::TrialRecord& r = out.record;
  std::printf(
      "%s trial %d (seed %llu): %s — %s after %.1f s simulated (%.2f s wall, %.0f× real time)\n",
      label.c_str(), r.trial, static_cast<unsigned long long>(r.seed), trial::to_string(r.outcome),
      r.stop_reason.c_str(), r.sim_time_s, r.wall_time_s,
      r.sim_time_s / std::max(1e-9, r.wall_time_s));
  print_metrics("Observer", r.observer);
  print_metrics("truth", r.truth);
  std::printf("  %d transitions; time share:", r.transitions_total);
  for (int i = 0; i < kBehaviorStateCount; ++i)
    if (r.time_share[static_cast<std::size_t>(i)] > 0.0005)
      std::printf(" %s %.1f%%", coop::to_string(static_cast<BehaviorState>(i)),
                  100 * r.time_share[static_cast<std::size_t>(i)]);
  std::printf("\n");
  const trial::LoopTimes& t = out.times;
  std::printf(
      "  host time: Observer render %.2f s, detect %.2f s, eyes %.2f s (%d of %d frames drawn), "
      "control %.2f "
      "s, "
      "physics %.2f s (%llu steps)\n",
      t.overhead_render_s, t.detect_s, t.eye_render_s, out.eye_frames_drawn, out.eye_frames,
      t.control_s, t.physics_s, static_cast<unsigned long long>(out.physics_steps));
  for (const std::string& f : files) std::printf("  wrote %s\n", f.c_str());
  for (const std::string& f : out.media_files) std::printf("  wrote %s\n", f.c_str());
  return rc;
}

}  // namespace coop::cli
