// The `coop` tool's commands (one file each) and their shared option parsing.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/record.hpp"

namespace coop::cli {

/// A usage error: bad or unknown option. Printed with the usage line, exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Options shared by `run` and `batch`.
struct CommonOptions {
  std::vector<std::string> scenarios;
  std::vector<sim::Override> overrides;
  std::vector<std::string> override_texts;  ///< as given, to pass on to workers
  std::optional<std::uint64_t> seed;
  std::string out_dir;
};

struct RunOptions {
  CommonOptions common;
  int trial = 0;
  bool video = false, timelapse = false, overlay = false;
  bool quiet = false;
  /// Worker mode (set by `batch`): media go to DIR/plots, nothing is printed but errors.
  bool worker = false;
  /// --robots-external: the robots are coop-robot processes (linked with the simulator's
  /// libkhepera) and the world runs at the wall clock's pace (issue 19).
  bool robots_external = false;
  std::vector<std::string> robot_command;  ///< --robot-wrapper words, then --robot-exe
  double pace = 1.0;
  double robot_watchdog_s = 0.2;
  int rt_priority = 5;  ///< SCHED_RR priority of the simulator and its robots; 0: normal
  std::vector<std::string> faults;  ///< --fault KIND:START_S:DURATION_S, as given
};

struct BatchOptions {
  CommonOptions common;
  std::optional<int> trials;  ///< per scenario; default: each scenario's experiment.trials
  int jobs = 1;
  int timelapse_trials = 3;  ///< first trials of each scenario that also write a time-lapse
  bool progress_bar = true;  ///< on a terminal
};

RunOptions parse_run(const std::vector<std::string>& args);
BatchOptions parse_batch(const std::vector<std::string>& args);

int cmd_run(const RunOptions& options);
/// `coop run --robots-external`.
int cmd_run_external(const RunOptions& options);
int cmd_batch(const BatchOptions& options, const std::string& self_exe);
/// Re-makes records.jsonl/.csv, summary.md/.csv and the plots from DIR's per-trial files.
int cmd_summarize(const std::string& dir);

/// Writes an error record for a trial that could not run (a batch never loses a trial).
void save_error_record(const sim::Scenario& scenario, const RunOptions& options,
                       const std::string& what);

/// One line of a trial's metrics ("Observer", "truth").
void print_metrics(const char* source, const trial::MetricSet& metrics);

/// Loads a scenario with overrides; ScenarioError propagates (file:line:column message).
/// Throws UsageError naming `scenario` if base_seed + last_trial does not fit in 64 bits.
void check_trial_seeds(std::uint64_t base_seed, int last_trial, const std::string& scenario);

sim::Scenario load(const std::string& path, const std::vector<sim::Override>& overrides);

}  // namespace coop::cli
