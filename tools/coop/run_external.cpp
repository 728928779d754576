// `coop run --robots-external`: one trial with the robot programs in the loop (issue 19).
#include <sched.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "campaign.hpp"
#include "cli.hpp"
#include "coop/trial/realtime_trial.hpp"
#include "coop_tool.hpp"

namespace coop::cli {
namespace {

std::atomic<bool> interrupted{false};

extern "C" void on_stop_signal(int) {
  interrupted = true;
}

// "observer:30:5", "frame:20:2" or "i2c:25:1" (kind, start and duration in simulated seconds).
void add_fault(const std::string& text, trial::RealtimeFaults& f) {
  const std::size_t a = text.find(':'), b = text.find(':', a == std::string::npos ? a : a + 1);
  double start = 0, duration = 0;
  char* end = nullptr;
  bool ok = a != std::string::npos && b != std::string::npos;
  if (ok) {
    start = std::strtod(text.c_str() + a + 1, &end);
    ok = end == text.c_str() + b && start >= 0;
    duration = std::strtod(text.c_str() + b + 1, &end);
    ok = ok && *end == '\0' && duration > 0;
  }
  const std::string kind = ok ? text.substr(0, a) : "";
  if (kind == "observer") {
    f.observer_stop_start_s = start;
    f.observer_stop_duration_s = duration;
  } else if (kind == "frame") {
    f.library.frame_stall_start_s = start;
    f.library.frame_stall_duration_s = duration;
  } else if (kind == "i2c") {
    f.library.i2c_fail_start_s = start;
    f.library.i2c_fail_duration_s = duration;
  } else {
    throw UsageError("--fault: expected observer|frame|i2c:START_S:DURATION_S, got '" + text + "'");
  }
}

// Round-robin real-time scheduling for this process; the threads and robot processes it starts
// afterwards inherit it. On a shared PC normal scheduling stalls a process for 200 ms and more
// (measured here under a load of 9 on 2 cores: lags of 0.2–0.5 s, robot watchdogs firing;
// with SCHED_RR 5: a worst lag of 11 ms). The processes sleep almost all the time, and the
// kernel's RT throttling keeps 5 % of the CPU for everything else.
std::string set_realtime_scheduling(int priority) {
  if (priority <= 0) return "normal (--rt-priority 0)";
  const int max = sched_get_priority_max(SCHED_RR);
  sched_param p{};
  p.sched_priority = std::min(priority, max);
  if (sched_setscheduler(0, SCHED_RR, &p) != 0) {
    const std::string why = std::strerror(errno);
    std::fprintf(stderr,
                 "coop: warning: cannot use SCHED_RR (%s): normal scheduling, robot watchdogs "
                 "may fire on a busy machine (see --robot-watchdog-s)\n",
                 why.c_str());
    return "normal (SCHED_RR refused: " + why + ")";
  }
  return "SCHED_RR " + std::to_string(p.sched_priority);
}

void print_link(const char* name, const trial::LinkCounters& c) {
  if (!c.parsed) {
    std::printf(" %s: no status line", name);
    return;
  }
  std::printf(" %s recv %llu ok %llu malformed %llu badkey %llu replayed %llu", name,
              static_cast<unsigned long long>(c.received),
              static_cast<unsigned long long>(c.accepted),
              static_cast<unsigned long long>(c.malformed),
              static_cast<unsigned long long>(c.unauthenticated),
              static_cast<unsigned long long>(c.replayed));
}

void print_report(const trial::RealtimeOutput& out) {
  const trial::TrialRecord& r = out.trial.record;
  const trial::RealtimeReport& rt = out.realtime;
  std::printf("%s trial %d (seed %llu), robots external: %s — %s after %.1f s simulated\n",
              r.scenario.c_str(), r.trial, static_cast<unsigned long long>(r.seed),
              trial::to_string(r.outcome), r.stop_reason.c_str(), r.sim_time_s);
  std::printf(
      "  pace %.4f simulated s per wall s over %.1f s; worst lag %.1f ms, mean %.2f ms; %d "
      "slips (%.2f s); startup %.2f s, shutdown %.2f s; %s\n",
      rt.pace, rt.wall_s, 1e3 * rt.worst_lag_s, 1e3 * rt.mean_lag_s, rt.slips, rt.slipped_s,
      rt.startup_s, rt.shutdown_s, rt.scheduling.c_str());
  print_metrics("Observer", r.observer);
  print_metrics("truth", r.truth);
  for (const trial::RobotProcessReport& b : rt.robots) {
    std::printf("  robot %d: exit %d, %s;", b.robot_id, b.exit_code,
                b.safe_stop ? b.stop_line.c_str() : "NO safe stop logged");
    print_link("observer", b.observer);
    print_link("; peers", b.peers);
    std::printf("; %llu frames, %llu injected I2C errors\n",
                static_cast<unsigned long long>(b.library.frames),
                static_cast<unsigned long long>(b.library.i2c_errors));
  }
  std::printf("  shutdown %s\n", rt.clean_shutdown() ? "clean" : "NOT clean");
}

}  // namespace

int cmd_run_external(const RunOptions& o) {
  const sim::Scenario sc = load(o.common.scenarios.front(), o.common.overrides);
  check_trial_seeds(o.common.seed.value_or(sc.experiment.seed), o.trial, sc.source_file);
  const std::string label = trial::scenario_label(sc);
  const std::string stem = trial::trial_stem(o.common.out_dir, label, o.trial);
  trial::RealtimeOptions ro;
  ro.trial.trial = o.trial;
  ro.trial.base_seed = o.common.seed;
  ro.robot_command = o.robot_command;
  // The robot program by its whole path (it is started beside its robot file's folder).
  if (ro.robot_command.back().find('/') != std::string::npos)
    ro.robot_command.back() = std::filesystem::absolute(ro.robot_command.back()).string();
  ro.work_dir = stem + "_robots";
  ro.pace = o.pace;
  ro.robot_watchdog_s = o.robot_watchdog_s;
  for (const std::string& f : o.faults) add_fault(f, ro.faults);
  ro.interrupt = &interrupted;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);

  // Before any thread exists (OSMesa's, the server's), so that all of them inherit it.
  const std::string scheduling = set_realtime_scheduling(o.rt_priority);
  trial::RealtimeOutput out;
  try {
    trial::SharedRenderContext gl;
    out = trial::run_realtime_trial(sc, ro, gl);
  } catch (const std::exception& e) {
    save_error_record(sc, o, e.what());
    throw;
  }
  out.realtime.scheduling = scheduling;
  out.trial.record.scenario_hash =
      scenario_hash(o.common.scenarios.front(), o.common.override_texts);
  out.trial.record.version = COOP_VERSION;
  std::vector<std::string> files = trial::save_trial(out.trial, stem);
  // Beside the robot files and logs: a trial_*.json in the trial folder would be read as a record.
  const std::string rt_path = ro.work_dir + "/realtime.json";
  {
    std::ofstream f(rt_path);
    f << trial::realtime_report_json(out.realtime) << '\n';
    if (!f) throw std::runtime_error(rt_path + ": cannot write");
  }
  files.push_back(rt_path);
  if (!o.quiet) {
    print_report(out);
    for (const std::string& f : files) std::printf("  wrote %s\n", f.c_str());
    std::printf("  robot files and logs in %s\n", ro.work_dir.c_str());
  }
  if (out.realtime.interrupted) return tool::kExitInterrupted;
  if (out.trial.record.outcome == trial::Outcome::kError || !out.realtime.clean_shutdown())
    return tool::kExitInternal;
  return out.trial.record.outcome == trial::Outcome::kSuccess ? tool::kExitOk : tool::kExitFailed;
}

}  // namespace coop::cli
