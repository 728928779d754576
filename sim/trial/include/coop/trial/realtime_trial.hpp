// A trial with the robot programs in the loop (issue 19): the world steps at the wall clock's
// pace and the robots are external processes, coop-robot linked with the simulator-libkhepera
// (platform/khepera_sim), host-built or armhf under qemu-arm. They reach the world over a Unix
// socket (sim/robot_link), get the Observer's points from this process's publisher over the
// authenticated UDP link, and exchange status flags with each other over UDP, as in the lab.
//
// Wall-clock jitter: the world keeps its fixed step; each step runs when its wall instant comes
// (t0 + step·dt / pace). A step that comes late runs at once, and the ones after it back to back
// until the world has caught up, so a short stall (a slow frame, a busy machine) changes nothing
// of the simulated-to-wall relation. A lag beyond max_lag_s is not caught up: the schedule slips
// by it (simulated time falls behind the wall by that much, counted). Pace, worst lag and slips
// are reported. The robots are served on the server's own thread, so Observer frames never hold
// up their I2C calls; against a busy machine, `coop` runs all of it under SCHED_RR. The trace,
// record and metrics are those of an in-process trial.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "coop/behaviors/controller.hpp"
#include "coop/robot_link/server.hpp"
#include "coop/trial/trial.hpp"

namespace coop::trial {

/// Faults for a trial, in simulated seconds (a negative start: none).
struct RealtimeFaults {
  double observer_stop_start_s = -1.0;  ///< the publisher sends nothing for this long
  double observer_stop_duration_s = 0.0;
  robot_link::LibraryFaults library;  ///< I2C failures, one stalled kb_frameRead
};

struct RealtimeOptions {
  TrialOptions trial;  ///< index, seed (media are not made in this mode)
  /// The robot program and any leading words (e.g. {"qemu-arm-static", "path/coop-robot"}); the
  /// robot file's path is appended.
  std::vector<std::string> robot_command;
  std::string work_dir;             ///< robot files, key, socket, robot logs (created)
  double pace = 1.0;                ///< simulated seconds per wall second asked for
  double max_lag_s = 0.25;          ///< beyond this the schedule slips instead of catching up
  double startup_timeout_s = 30.0;  ///< for every robot to open its dsPIC and camera
  double shutdown_grace_s = 5.0;    ///< SIGTERM → exit, before SIGKILL
  /// The robots' watchdog (robot file watchdog_s). The robot's own 0.2 s by default; a busy PC
  /// that stalls processes for longer than that needs more (docs/khepera4.md §9).
  double robot_watchdog_s = 0.2;
  RealtimeFaults faults;
  const std::atomic<bool>* interrupt = nullptr;  ///< set (by a signal handler) to stop early
};

/// A link reader's counters as a robot logs them ("recv N ok N malformed N badkey N ...").
struct LinkCounters {
  bool parsed = false;
  std::uint64_t received = 0, accepted = 0, malformed = 0, unauthenticated = 0, replayed = 0,
                ignored = 0, lost = 0;
};

struct RobotProcessReport {
  int robot_id = 0;
  int exit_code = -1;      ///< 0 normal stop; 128 + signal if killed
  bool safe_stop = false;  ///< its log ends with the safe-stop line
  std::string stop_line;
  LinkCounters observer, peers;  ///< from the last status line of its log
  robot_link::RobotLinkCounters library;
  std::string log_file;
};

struct RealtimeReport {
  std::string robot_command;
  std::string scheduling;  ///< how the simulator and robots were scheduled (set by the caller)
  double startup_s = 0.0;  ///< spawn until every robot had connected
  double wall_s = 0.0;     ///< paced part: the world's first step to its last
  double sim_s = 0.0;
  double pace = 0.0;  ///< achieved: sim_s / wall_s
  double worst_lag_s = 0.0;
  double mean_lag_s = 0.0;
  int slips = 0;
  double slipped_s = 0.0;
  double shutdown_s = 0.0;  ///< SIGTERM until every robot had exited
  bool interrupted = false;
  std::vector<RobotProcessReport> robots;
  /// Every robot exited 0 after its safe-stop sequence.
  bool clean_shutdown() const;
};

struct RealtimeOutput {
  TrialOutput trial;
  RealtimeReport realtime;
};

/// Runs one trial with external robot processes, drawing with `context`. Throws on a setup
/// failure (scenario placement, socket, a robot that never connects); every robot process is
/// reaped on every way out.
RealtimeOutput run_realtime_trial(const sim::Scenario& scenario, const RealtimeOptions& options,
                                  SharedRenderContext& context);

/// The report as one JSON object.
std::string realtime_report_json(const RealtimeReport& report);

/// Transitions logged by coop-robot ("12.340 SEARCH -> APPROACH (red blob seen)"), their times
/// shifted by `offset_s`; other lines are skipped.
std::vector<Transition> parse_robot_log_transitions(const std::string& log_text, double offset_s);
/// Parses "recv 3 ok 2 malformed 0 badkey 1 replayed 0 ignored 0".
LinkCounters parse_link_counters(const std::string& text);

}  // namespace coop::trial
