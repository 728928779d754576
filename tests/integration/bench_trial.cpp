// An Exp A trial with everything in the loop: real-time factor on one core and peak memory, in
// pixel mode (1920×1080 Observer frames through the real pipeline, both robot eyes rendered) and
// in projected mode (no frame drawn). Each configuration runs in its own child process, so its
// peak memory is its own; OpenCV and llvmpipe run on the trial's thread (the one-core claim).
// The same trial also runs as a fresh `coop run` process (exec'd, as a batch worker is), whose
// peak resident memory is the per-process figure of docs/experiments.md.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/trial.hpp"

namespace {

// Peak resident set size of this process (VmHWM), MiB.
double peak_rss_mib() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kib = 0;
      in >> kib;
      return kib / 1024.0;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0.0;
}

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// What the child reports back through a pipe.
struct ChildResult {
  double wall_s = 0, cpu_s = 0, sim_s = 0, peak_mib = 0;
  double render_s = 0, detect_s = 0, eye_s = 0, control_s = 0, physics_s = 0;
  double obs_frames = 0, eye_frames = 0, eye_drawn = 0, steps = 0, success = 0, obs_hz = 0;
  int ok = 0;
};

ChildResult run_in_child(const std::vector<coop::sim::Override>& overrides, int trial) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    cv::setNumThreads(1);
    setenv("LP_NUM_THREADS", "0", 1);  // llvmpipe rasterises on the calling thread (one core)
    ChildResult r;
    try {
      const coop::sim::Scenario sc = coop::sim::load_scenario("scenarios/exp_a.yaml", overrides);
      coop::trial::TrialOptions opt;
      opt.trial = trial;
      coop::trial::SharedRenderContext gl;  // created in the timed part, as a worker's is
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_s();
      const coop::trial::TrialOutput out = coop::trial::run_trial(sc, opt, gl);
      r.cpu_s = thread_cpu_s() - c0;
      r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.sim_s = out.record.sim_time_s;
      r.peak_mib = peak_rss_mib();
      r.render_s = out.times.overhead_render_s;
      r.detect_s = out.times.detect_s;
      r.eye_s = out.times.eye_render_s;
      r.control_s = out.times.control_s;
      r.physics_s = out.times.physics_s;
      r.obs_frames = out.record.observer_frames;
      r.eye_frames = out.eye_frames;
      r.eye_drawn = out.eye_frames_drawn;
      r.steps = static_cast<double>(out.physics_steps);
      r.success = out.record.outcome == coop::trial::Outcome::kSuccess ? 1 : 0;
      r.obs_hz = sc.experiment.observer.rate_hz;
      r.ok = 1;
    } catch (...) {
      r.ok = 0;
    }
    const ssize_t n = write(fds[1], &r, sizeof r);
    _exit(n == static_cast<ssize_t>(sizeof r) ? 0 : 1);
  }
  close(fds[1]);
  ChildResult r;
  const ssize_t n = read(fds[0], &r, sizeof r);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (n != static_cast<ssize_t>(sizeof r)) r.ok = 0;
  return r;
}

// Peak resident memory (MiB) of `coop run scenarios/exp_a.yaml --trial N` with `overrides`, a
// process of its own from exec to exit (shared-library pages included); 0 if it failed.
double coop_process_peak_mib(const std::vector<coop::sim::Override>& overrides, int trial) {
  std::string out = (std::filesystem::temp_directory_path() / "coop_bench_trial_XXXXXX").string();
  if (mkdtemp(out.data()) == nullptr) return 0.0;
  std::vector<std::string> args = {
      COOP_EXE, "run", "scenarios/exp_a.yaml", "--trial", std::to_string(trial), "--out", out};
  for (const coop::sim::Override& o : overrides) {
    args.push_back("--set");
    args.push_back(o.key_path + "=" + o.value);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("LP_NUM_THREADS", "0", 1);
    if (freopen("/dev/null", "w", stdout) == nullptr) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  const bool ran = pid > 0 && wait4(pid, &status, 0, &usage) == pid && WIFEXITED(status) &&
                   WEXITSTATUS(status) == 0;
  std::error_code ec;
  std::filesystem::remove_all(out, ec);
  if (!ran) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
}

// Arguments: the Observer's frame rate in Hz (0 = the scenario's own, 2 Hz) and the mode
// (0 = pixels, 1 = projected Observer and eyes).
void BM_ExpATrial(benchmark::State& state) {
  std::vector<coop::sim::Override> overrides;
  if (state.range(0) > 0) overrides.push_back({"observer.rate_hz", std::to_string(state.range(0))});
  if (state.range(1) == 1) {
    overrides.push_back({"observer.mode", "projected"});
    overrides.push_back({"eye.mode", "projected"});
  }
  ChildResult r;
  for (auto _ : state) {
    r = run_in_child(overrides, 3);  // a typical trial (about 2 simulated minutes)
    if (!r.ok) {
      state.SkipWithError("the trial's child process failed");
      return;
    }
    state.SetIterationTime(r.wall_s);
  }
  const double process_peak_mib = coop_process_peak_mib(overrides, 3);
  if (process_peak_mib <= 0.0) {
    state.SkipWithError("coop run failed");
    return;
  }
  state.counters["sim_s"] = r.sim_s;
  state.counters["rtf"] = r.sim_s / r.wall_s;  // simulated seconds per wall second, one core
  // Per CPU second of the trial's thread: on a shared machine the wall clock also counts the
  // others' work.
  state.counters["rtf_cpu"] = r.sim_s / r.cpu_s;
  // The forked child's peak (it shares the pages this process had touched before the fork),
  // and the whole `coop run` process's (libOSMesa and the media module loaded only if used).
  state.counters["peak_MiB"] = r.peak_mib;
  state.counters["process_peak_MiB"] = process_peak_mib;
  state.counters["obs_hz"] = r.obs_hz;
  state.counters["obs_frames"] = r.obs_frames;
  state.counters["eye_frames"] = r.eye_frames;
  state.counters["ms_render_per_frame"] = 1000.0 * r.render_s / std::max(1.0, r.obs_frames);
  state.counters["ms_detect_per_frame"] = 1000.0 * r.detect_s / std::max(1.0, r.obs_frames);
  state.counters["eye_frames_drawn"] = r.eye_drawn;  // the rest no controller state read
  state.counters["ms_eye_per_frame"] = 1000.0 * r.eye_s / std::max(1.0, r.eye_drawn);
  state.counters["us_per_step_cpu"] = 1e6 * r.cpu_s / std::max(1.0, r.steps);
  const double parts = r.render_s + r.detect_s + r.eye_s + r.control_s + r.physics_s;
  state.counters["share_observer"] = (r.render_s + r.detect_s) / std::max(1e-9, parts);
  state.counters["share_physics"] = r.physics_s / std::max(1e-9, parts);
  state.counters["success"] = r.success;
}
// One trial is a fraction of a second to a minute: one iteration, the child's wall time.
BENCHMARK(BM_ExpATrial)
    ->ArgNames({"obs_hz", "projected"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({10, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({10, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseManualTime();

}  // namespace
