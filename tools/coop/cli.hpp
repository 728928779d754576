// The `coop` tool's commands (one file each) and their shared option parsing.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/record.hpp"
#include "coop_args.hpp"

namespace coop::cli {

/// A usage error: bad or unknown option. Printed with the usage line, exit code 2.
using UsageError = tool::UsageError;

/// Bad input that is not a command-line mistake (a folder that is not a results folder, a resume
/// refused): exit code 2, printed without the usage text.
class InputError : public std::runtime_error {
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

/// `--slurm`: submit the trials as a job array instead of running them here.
struct SlurmOptions {
  bool enabled = false;
  std::string partition;  ///< --partition P (default: the cluster's)
  std::string time;       ///< --time T per array task, as sbatch takes it
  bool dry_run = false;   ///< print the scripts, submit nothing
  int chunk = 1;          ///< trials per array task
};

struct BatchOptions {
  CommonOptions common;
  std::optional<int> trials;  ///< per scenario; default: each scenario's experiment.trials
  int jobs = 1;
  int timelapse_trials = 3;  ///< first trials of each scenario that also write a time-lapse
  bool progress_bar = true;  ///< on a terminal
  bool force = false;        ///< resume over records of another scenario hash, version or seed
  bool fresh = false;        ///< delete such records and start those scenarios again
  SlurmOptions slurm;
};

/// `coop sweep`: one batch per point of the grid's cross product (and per seed set).
struct SweepOptions {
  BatchOptions batch;  ///< common.scenarios holds the one scenario
  /// One axis per --grid: its keys (several for a linked axis, `k1,k2=a:b,c:d`) and values.
  struct Axis {
    std::vector<std::string> keys;
    std::vector<std::vector<std::string>> values;  ///< per point, one value per key
  };
  std::vector<Axis> axes;
  std::vector<std::uint64_t> seeds;  ///< --seeds S1,S2 (default: the scenario's seed)
};

/// One trial to run.
struct Job {
  std::string scenario_path;
  std::string label;
  sim::Scenario scenario;  // loaded once up front: bad files fail before anything runs
  int trial = 0;
  std::uint64_t base_seed = 0;
  std::string hash;
};

/// Local time as YYYYmmdd-HHMMSS, for default results folders that never overwrite another.
std::string timestamp();

RunOptions parse_run(const std::vector<std::string>& args);
BatchOptions parse_batch(const std::vector<std::string>& args);
SweepOptions parse_sweep(const std::vector<std::string>& args);

int cmd_run(const RunOptions& options);
/// `coop run --robots-external`.
int cmd_run_external(const RunOptions& options);
int cmd_batch(const BatchOptions& options, const std::string& self_exe);
int cmd_sweep(const SweepOptions& options, const std::string& self_exe);
/// Re-makes records.jsonl/.csv, summary.md/.csv, the plots and report.html from DIR's
/// per-trial files (a sweep folder: every point, then sweep.csv and its plots).
int cmd_summarize(const std::string& dir);
/// A sweep folder: each point's summary, sweep.csv, the sweep plots and report.html.
int summarize_sweep(const std::string& dir);
/// `coop report DIR`: report.html only.
int cmd_report(const std::string& dir);

/// What a batch will do: the scenarios (labels in order), the trials still to run, the manifest.
struct BatchPlan {
  std::vector<std::string> labels;
  std::vector<Job> jobs;
  BatchManifest manifest;
};
/// Loads and checks every scenario and matches the folder's records (resume); throws UsageError
/// when records of another scenario, version or seed are in the way (no --force / --fresh).
BatchPlan plan_batch(const BatchOptions& options);
/// Holds SIGINT, SIGTERM, SIGHUP and SIGCHLD for the rest of the process (blocked, with a handler
/// in place of an inherited SIG_IGN), so none is lost before run_local takes them. Call first.
void hold_stop_signals();
/// A stop signal held and not yet taken (0: none).
int pending_stop_signal();
/// Runs the plan's trials over worker processes; returns the stop signal (0: ran to the end).
int run_local(const BatchPlan& plan, const BatchOptions& options, const std::string& self_exe);
/// The `coop run --worker` command line of one trial.
std::vector<std::string> worker_args(const std::string& exe, const Job& job,
                                     const BatchOptions& options);

/// A results folder's state against its manifest, and the exit code it means.
struct FolderStatus {
  int expected = 0, successes = 0, timeouts = 0, errors = 0, missing = 0;
  int exit_code() const;
};
/// Whether DIR/trials holds any record.
bool scan_any_records(const std::string& dir);
/// Figures whose data is written but not drawn yet, and the folders whose report waits for them:
/// a sweep draws every point's figures in one run of the plotting script (one matplotlib import).
struct PendingPlots {
  std::vector<std::string> plots_dirs, figures, reports;
};
/// Scenarios in `order` first (as given to batch), the others alphabetically; trials by index.
/// With `pending`, the figures and report.html are left to the caller (added to `pending`).
FolderStatus summarize_dir(const std::string& dir, const std::vector<std::string>& order,
                           PendingPlots* pending = nullptr);
/// Writes DIR/report.html from the files summarize_dir wrote; returns its path.
std::string write_report(const std::string& dir);

/// Submits batches (one options set and plan each, all sharing `slurm`) as Slurm job arrays
/// with one merge job (`coop summarize merge_dir`) after them.
int submit_slurm(const std::vector<std::pair<BatchOptions, BatchPlan>>& batches,
                 const SlurmOptions& slurm, const std::string& self_exe,
                 const std::string& merge_dir);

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
