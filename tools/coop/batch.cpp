// `coop batch`: N trials per scenario over -j worker processes (posix_spawn of this executable
// as `coop run --worker`). Each worker writes its own record file, so a crash loses nothing but
// its own trial, which is then recorded as an error.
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

#include "cli.hpp"
#include "coop/trial/trial.hpp"

extern char** environ;

namespace coop::cli {
namespace {

namespace fs = std::filesystem;

struct Job {
  std::string scenario_path;
  std::string label;
  sim::Scenario scenario;  // loaded once up front: bad files fail before anything runs
  int trial = 0;
  std::uint64_t base_seed = 0;
};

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

// Progress on stderr: a redrawn bar on a terminal, one line per finished trial otherwise.
class Progress {
 public:
  Progress(int total, bool bar)
      : total_(total), bar_(bar && isatty(STDERR_FILENO)), start_(now()) {}
  void finished(const Job& job, const trial::TrialRecord& r) {
    ++done_;
    if (r.outcome == trial::Outcome::kSuccess) ++ok_;
    if (r.outcome == trial::Outcome::kError) ++errors_;
    const double elapsed = now() - start_;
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

 private:
  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  int total_, done_ = 0, ok_ = 0, errors_ = 0;
  bool bar_;
  double start_;
};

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
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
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

// The worker's record; if it left none (crash, kill), an error record written in its place.
trial::TrialRecord collect(const Job& job, const BatchOptions& o, int wait_status) {
  const std::string stem = trial::trial_stem(o.common.out_dir, job.label, job.trial);
  const std::string record_path = stem + ".json";
  if (fs::exists(record_path)) {
    try {
      const auto recs = trial::read_records_jsonl(record_path);
      if (!recs.empty()) return recs.front();
    } catch (const std::exception&) {
      // Fall through: an unreadable record is replaced by an error record.
    }
  }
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
  trial::save_trial(out, stem);
  return out.record;
}

}  // namespace

int summarize_dir(const std::string& dir, const std::vector<std::string>& order);

int cmd_batch(const BatchOptions& o, const std::string& exe) {
  // Load every scenario first: a bad file or override stops the batch before it starts.
  std::vector<Job> jobs;
  std::vector<std::string> labels;
  std::vector<sim::Scenario> loaded;
  for (const std::string& path : o.common.scenarios) {
    loaded.push_back(load(path, o.common.overrides));
    const std::string label = trial::scenario_label(loaded.back());
    for (const std::string& l : labels)
      if (l == label) throw UsageError("batch: two scenarios are both named '" + label + "'");
    labels.push_back(label);
  }
  for (const sim::Scenario& sc : loaded)
    check_trial_seeds(o.common.seed.value_or(sc.experiment.seed),
                      o.trials.value_or(sc.experiment.trials) - 1, sc.source_file);
  for (std::size_t i = 0; i < loaded.size(); ++i) {
    const sim::Scenario& sc = loaded[i];
    // A fresh start for this scenario's trials in the folder.
    const fs::path dir = fs::path(trial::trial_stem(o.common.out_dir, labels[i], 0)).parent_path();
    fs::remove_all(dir);
    fs::create_directories(dir);
    const int n = o.trials.value_or(sc.experiment.trials);
    for (int k = 0; k < n; ++k)
      jobs.push_back(
          Job{o.common.scenarios[i], labels[i], sc, k, o.common.seed.value_or(sc.experiment.seed)});
  }
  fs::create_directories(fs::path(o.common.out_dir) / "plots");

  Progress progress(static_cast<int>(jobs.size()), o.progress_bar);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int errors = 0;
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < o.jobs) {
      const Job& job = jobs[next];
      const std::string log = trial::trial_stem(o.common.out_dir, job.label, job.trial) + ".log";
      running[spawn(worker_args(exe, job, o), log)] = next++;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Job& job = jobs[it->second];
    running.erase(it);
    const trial::TrialRecord r = collect(job, o, status);
    if (r.outcome == trial::Outcome::kError) ++errors;
    progress.finished(job, r);
  }
  const int rc = summarize_dir(o.common.out_dir, labels);
  if (errors)
    std::fprintf(stderr,
                 "coop: %d trial(s) ended in an error; see the .log files under %s/trials\n",
                 errors, o.common.out_dir.c_str());
  return rc;
}

}  // namespace coop::cli
