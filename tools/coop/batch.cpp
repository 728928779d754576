// `coop batch`: N trials per scenario over -j worker processes (posix_spawn of this executable
// as `coop run --worker`). Each worker writes its own record file atomically, so a crash or a
// kill loses nothing but its own trial. Re-running the same command resumes: trials whose
// record matches the scenario hash, seed and version are skipped. SIGINT/SIGTERM (even when
// inherited as ignored) stop the workers, keep what finished, summarise it and exit 130.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "campaign.hpp"
#include "cli.hpp"
#include "coop/trial/plots.hpp"
#include "coop/trial/trial.hpp"
#include "coop_tool.hpp"

extern char** environ;

namespace coop::cli {
namespace {

namespace fs = std::filesystem;

std::string clock_text(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Progress on stderr: a redrawn bar on a terminal, one line per finished trial otherwise.
class Progress {
 public:
  Progress(int total, bool bar)
      : total_(total), bar_(bar && isatty(STDERR_FILENO)), start_(now_s()) {}
  void finished(const Job& job, const trial::TrialRecord& r) {
    ++done_;
    if (r.outcome == trial::Outcome::kSuccess) ++ok_;
    if (r.outcome == trial::Outcome::kError) ++errors_;
    const double elapsed = now_s() - start_;
    const double eta = done_ ? elapsed / done_ * (total_ - done_) : -1;
    if (bar_) {
      const int width = 30, filled = total_ ? width * done_ / total_ : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d  %3d%%  ok %d  err %d  elapsed %s  ETA %s   ",
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done_,
                   total_, total_ ? 100 * done_ / total_ : 100, ok_, errors_,
                   clock_text(elapsed).c_str(), clock_text(eta).c_str());
      if (done_ == total_) std::fputc('\n', stderr);
    } else {
      std::fprintf(
          stderr, "[%d/%d] %s trial %d: %s (%s, %.1f s simulated, %.1f s wall) elapsed %s ETA %s\n",
          done_, total_, job.label.c_str(), job.trial, trial::to_string(r.outcome),
          r.stop_reason.c_str(), r.sim_time_s, r.wall_time_s, clock_text(elapsed).c_str(),
          clock_text(eta).c_str());
    }
    std::fflush(stderr);
  }
  void interrupted() {
    if (bar_) std::fputc('\n', stderr);
  }

 private:
  int total_, done_ = 0, ok_ = 0, errors_ = 0;
  bool bar_;
  double start_;
};

// The worker's process: its own process group (a terminal's Ctrl-C reaches only the batch,
// which stops the workers itself), default signal actions and an empty signal mask (the batch
// blocks SIGINT/SIGTERM/SIGCHLD and may have inherited SIGINT as ignored).
pid_t spawn(const std::vector<std::string>& args, const std::string& log_path) {
  std::vector<char*> argv;
  for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // The worker's stdout and stderr go to its log; stdin from /dev/null.
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGINT, SIGTERM, SIGCHLD, SIGHUP}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error(std::string("cannot start a worker: ") + std::strerror(rc));
  return pid;
}

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

std::optional<trial::TrialRecord> read_record(const std::string& path) {
  if (!fs::exists(path)) return std::nullopt;
  try {
    const auto recs = trial::read_records_jsonl(path);
    if (!recs.empty()) return recs.front();
  } catch (const std::exception&) {
    // An unreadable record is treated as none.
  }
  return std::nullopt;
}

// The worker's record; if it left none (crash, kill), an error record written in its place —
// unless the batch was stopping it: then the trial is simply not done (a resume runs it).
std::optional<trial::TrialRecord> collect(const Job& job, const std::string& out_dir,
                                          int wait_status, bool stopping) {
  const std::string stem = trial::trial_stem(out_dir, job.label, job.trial);
  if (auto r = read_record(stem + ".json")) return r;
  const bool interrupted = (WIFSIGNALED(wait_status) && (WTERMSIG(wait_status) == SIGTERM ||
                                                         WTERMSIG(wait_status) == SIGKILL)) ||
                           (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 130);
  if (stopping && interrupted) return std::nullopt;
  std::ostringstream why;
  if (WIFSIGNALED(wait_status))
    why << "worker killed by signal " << WTERMSIG(wait_status) << " ("
        << strsignal(WTERMSIG(wait_status)) << ")";
  else
    why << "worker exited with status " << WEXITSTATUS(wait_status) << " and no record";
  const std::string tail = last_line(stem + ".log");
  if (!tail.empty()) why << ": " << tail;
  trial::TrialOutput out;
  out.record.scenario = job.label;
  out.record.scenario_file = job.scenario.source_file;
  out.record.trial = job.trial;
  out.record.seed = trial::trial_seed(job.base_seed, job.trial);
  out.record.outcome = trial::Outcome::kError;
  out.record.stop_reason = why.str();
  out.record.scenario_hash = job.hash;
  out.record.version = COOP_VERSION;
  trial::save_trial(out, stem);
  return out.record;
}

const int kHeld[] = {SIGINT, SIGTERM, SIGHUP, SIGCHLD};

// The next held signal (0 after `timeout_s` without one; 0 s polls).
int wait_signal(double timeout_s) {
  sigset_t set;
  sigemptyset(&set);
  for (int s : kHeld) sigaddset(&set, s);
  const auto whole = static_cast<time_t>(timeout_s);
  const timespec ts{whole, static_cast<long>((timeout_s - static_cast<double>(whole)) * 1e9)};
  const int s = sigtimedwait(&set, nullptr, &ts);
  return s < 0 ? 0 : s;
}

bool is_stop(int sig) {
  return sig == SIGINT || sig == SIGTERM || sig == SIGHUP;
}

}  // namespace

std::vector<std::string> worker_args(const std::string& exe, const Job& job,
                                     const BatchOptions& o) {
  std::vector<std::string> a = {exe,
                                "run",
                                job.scenario_path,
                                "--worker",
                                "--trial",
                                std::to_string(job.trial),
                                "--seed",
                                std::to_string(job.base_seed),
                                "--out",
                                o.common.out_dir};
  for (const std::string& kv : o.common.override_texts) a.insert(a.end(), {"--set", kv});
  if (job.trial < o.timelapse_trials) a.push_back("--timelapse");
  return a;
}

BatchPlan plan_batch(const BatchOptions& o) {
  // Load every scenario first: a bad file or override stops the batch before it starts.
  BatchPlan plan;
  std::vector<sim::Scenario> loaded;
  for (const std::string& path : o.common.scenarios) {
    loaded.push_back(load(path, o.common.overrides));
    const std::string label = trial::scenario_label(loaded.back());
    for (const std::string& l : plan.labels)
      if (l == label) throw UsageError("batch: two scenarios are both named '" + label + "'");
    plan.labels.push_back(label);
  }
  for (const sim::Scenario& sc : loaded)
    check_trial_seeds(o.common.seed.value_or(sc.experiment.seed),
                      o.trials.value_or(sc.experiment.trials) - 1, sc.source_file);
  plan.manifest.version = COOP_VERSION;
  plan.manifest.command = shell_command(g_command_line);
  std::string refusals;
  for (std::size_t i = 0; i < loaded.size(); ++i) {
    const sim::Scenario& sc = loaded[i];
    const std::string& label = plan.labels[i];
    const std::uint64_t base = o.common.seed.value_or(sc.experiment.seed);
    const int n = o.trials.value_or(sc.experiment.trials);
    const std::string hash = scenario_hash(o.common.scenarios[i], o.common.override_texts);
    plan.manifest.scenarios.push_back(
        ManifestScenario{label, o.common.scenarios[i], hash, base, n, o.common.override_texts});
    std::map<int, trial::TrialRecord> old = scan_records(o.common.out_dir, label);
    int stale = 0;
    std::string example;
    for (const auto& [k, r] : old) {
      if (r.scenario_hash == hash && r.version == COOP_VERSION &&
          r.seed == trial::trial_seed(base, k))
        continue;
      if (++stale == 1)
        example = "trial " + std::to_string(k) + " has scenario hash '" + r.scenario_hash +
                  "', version '" + r.version + "', seed " + std::to_string(r.seed) +
                  "; this run: '" + hash + "', '" + COOP_VERSION + "', " +
                  std::to_string(trial::trial_seed(base, k));
    }
    if (stale && o.fresh) {
      const fs::path dir = fs::path(o.common.out_dir) / "trials" / trial::safe_file_name(label);
      std::fprintf(stderr, "coop: --fresh: removing %zu earlier records of %s in %s\n", old.size(),
                   label.c_str(), dir.string().c_str());
      fs::remove_all(dir);
      old.clear();
    } else if (stale && !o.force) {
      refusals += "\n  " + label + ": " + std::to_string(stale) + " of " +
                  std::to_string(old.size()) + " records were made differently (" + example + ")";
      continue;
    }
    int skipped = 0, rerun_errors = 0;
    for (int k = 0; k < n; ++k) {
      const auto it = old.find(k);
      if (it != old.end() && it->second.outcome != trial::Outcome::kError) {
        ++skipped;
        continue;
      }
      if (it != old.end()) ++rerun_errors;
      plan.jobs.push_back(Job{o.common.scenarios[i], label, sc, k, base, hash});
    }
    if (skipped || rerun_errors)
      std::fprintf(
          stderr,
          "coop: %s: resuming in %s: %d of %d trials already done (skipped)%s%s, %d to run\n",
          label.c_str(), o.common.out_dir.c_str(), skipped, n,
          rerun_errors ? ", errored trials run again: " : "",
          rerun_errors ? std::to_string(rerun_errors).c_str() : "", n - skipped);
  }
  if (!refusals.empty())
    throw InputError("batch: " + o.common.out_dir +
                     " holds trials of a different scenario, version or seed; refusing to mix "
                     "them:" +
                     refusals +
                     "\nUse another --out, --fresh (delete those records and start again) or "
                     "--force (keep them and run only the missing trials).");
  return plan;
}

void hold_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = [](int) {};
  sigemptyset(&sa.sa_mask);
  sigset_t set;
  sigemptyset(&set);
  for (int s : kHeld) {
    sigaction(s, &sa, nullptr);
    sigaddset(&set, s);
  }
  sigprocmask(SIG_BLOCK, &set, nullptr);
}

int pending_stop_signal() {
  sigset_t set;
  sigpending(&set);
  for (int s : {SIGINT, SIGTERM, SIGHUP})
    if (sigismember(&set, s)) return s;
  return 0;
}

int run_local(const BatchPlan& plan, const BatchOptions& o, const std::string& exe) {
  fs::create_directories(fs::path(o.common.out_dir) / "plots");
  // Workers check it: a worker that outlived its batch stops (run.cpp, stop_with_batch).
  setenv("COOP_BATCH_PID", std::to_string(getpid()).c_str(), 1);
  Progress progress(static_cast<int>(plan.jobs.size()), o.progress_bar);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int errors = 0, stop_signal = 0;
  double stop_time = 0;
  bool killed = false;
  while ((next < plan.jobs.size() && !stop_signal) || !running.empty()) {
    // A signal that came while planning or spawning is taken before anything more starts.
    int sig = wait_signal(0.0);
    while (!is_stop(sig) && !stop_signal && next < plan.jobs.size() &&
           static_cast<int>(running.size()) < o.jobs) {
      const Job& job = plan.jobs[next];
      const std::string stem = trial::trial_stem(o.common.out_dir, job.label, job.trial);
      fs::create_directories(fs::path(stem).parent_path());
      running[spawn(worker_args(exe, job, o), stem + ".log")] = next++;
    }
    if (!sig) sig = wait_signal(1.0);
    if (is_stop(sig) && !stop_signal) {
      stop_signal = sig;
      stop_time = now_s();
      progress.interrupted();
      std::fprintf(stderr,
                   "coop: %s: stopping %zu running worker(s); finished records are kept, run the "
                   "same command again to resume\n",
                   strsignal(sig), running.size());
      for (const auto& [pid, index] : running) kill(pid, SIGTERM);
    } else if (stop_signal && !killed &&
               (sig == SIGINT || sig == SIGTERM || now_s() - stop_time > 10)) {
      killed = true;  // a second signal, or workers that ignore SIGTERM
      for (const auto& [pid, index] : running) kill(pid, SIGKILL);
    }
    int status = 0;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      const Job& job = plan.jobs[it->second];
      running.erase(it);
      const auto r = collect(job, o.common.out_dir, status, stop_signal != 0);
      if (!r) continue;
      if (r->outcome == trial::Outcome::kError) ++errors;
      progress.finished(job, *r);
    }
  }
  if (errors)
    std::fprintf(stderr,
                 "coop: %d trial(s) ended in an error; see the .log files under %s/trials\n",
                 errors, o.common.out_dir.c_str());
  return stop_signal;
}

int cmd_batch(const BatchOptions& o, const std::string& exe) {
  if (!o.slurm.enabled) hold_stop_signals();
  trial::require_plot_tool();  // a missing matplotlib stops the batch before any trial runs
  const BatchPlan plan = plan_batch(o);
  if (!o.slurm.dry_run) write_manifest(o.common.out_dir, plan.manifest);
  if (o.slurm.enabled) return submit_slurm({{o, plan}}, o.slurm, exe, o.common.out_dir);
  int stop_signal = run_local(plan, o, exe);
  FolderStatus status;
  if (!scan_any_records(o.common.out_dir)) {
    std::fprintf(stderr, "coop: no trial finished; nothing to summarise in %s\n",
                 o.common.out_dir.c_str());
  } else {
    status = summarize_dir(o.common.out_dir, plan.labels);
  }
  if (!stop_signal) stop_signal = pending_stop_signal();  // one that came while summarising
  if (stop_signal) {
    std::fprintf(stderr, "coop: interrupted (%s); %d of %d trials of this batch are missing\n",
                 strsignal(stop_signal), status.missing, status.expected);
    return tool::kExitInterrupted;
  }
  return status.exit_code();
}

}  // namespace coop::cli
