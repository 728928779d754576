#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "cli.hpp"

namespace coop::cli {
namespace {

std::uint64_t parse_u64(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || v[0] == '-' || *end != '\0' || errno == ERANGE)
    throw UsageError(opt + ": expected a non-negative integer, got '" + v + "'");
  return n;
}

int parse_int(const std::string& opt, const std::string& v, int min) {
  const std::uint64_t n = parse_u64(opt, v);
  if (n > 1000000 || static_cast<int>(n) < min)
    throw UsageError(opt + ": expected an integer ≥ " + std::to_string(min) + ", got '" + v + "'");
  return static_cast<int>(n);
}

double parse_positive(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(x > 0.0) || !std::isfinite(x))
    throw UsageError(opt + ": expected a positive number, got '" + v + "'");
  return x;
}

// Walks argv; handles the options every command shares. Returns false if `a` is not one.
class Args {
 public:
  explicit Args(const std::vector<std::string>& args) : args_(args) {}
  bool done() const { return i_ >= args_.size(); }
  const std::string& next() { return args_[i_++]; }
  const std::string& value(const std::string& opt) {
    if (done()) throw UsageError(opt + ": missing value");
    return next();
  }
  bool common(const std::string& a, CommonOptions& c) {
    if (a == "--set") {
      const std::string& kv = value(a);
      c.overrides.push_back(sim::parse_override(kv));
      c.override_texts.push_back(kv);
    } else if (a.rfind("--set=", 0) == 0) {
      c.overrides.push_back(sim::parse_override(a.substr(6)));
      c.override_texts.push_back(a.substr(6));
    } else if (a == "--seed") {
      c.seed = parse_u64(a, value(a));
    } else if (a == "--out") {
      c.out_dir = value(a);
      if (c.out_dir.empty()) throw UsageError("--out: expected a folder, got an empty name");
    } else if (!a.empty() && a[0] == '-') {
      return false;
    } else {
      c.scenarios.push_back(a);
    }
    return true;
  }

 private:
  const std::vector<std::string>& args_;
  std::size_t i_ = 0;
};

}  // namespace

RunOptions parse_run(const std::vector<std::string>& args) {
  RunOptions o;
  std::string exe;
  Args it(args);
  while (!it.done()) {
    const std::string a = it.next();
    if (a == "--trial")
      o.trial = parse_int(a, it.value(a), 0);
    else if (a == "--video")
      o.video = true;
    else if (a == "--timelapse")
      o.timelapse = true;
    else if (a == "--overlay")
      o.overlay = true;
    else if (a == "--quiet")
      o.quiet = true;
    else if (a == "--worker")
      o.worker = o.quiet = true;
    else if (a == "--robots-external")
      o.robots_external = true;
    else if (a == "--robot-exe")
      exe = it.value(a);
    else if (a == "--robot-wrapper")
      o.robot_command.push_back(it.value(a));
    else if (a == "--pace")
      o.pace = parse_positive(a, it.value(a));
    else if (a == "--rt-priority")
      o.rt_priority = parse_int(a, it.value(a), 0);
    else if (a == "--robot-watchdog-s")
      o.robot_watchdog_s = parse_positive(a, it.value(a));
    else if (a == "--fault")
      o.faults.push_back(it.value(a));
    else if (!it.common(a, o.common))
      throw UsageError("run: unknown option '" + a + "'");
  }
  if (o.robots_external) {
    if (exe.empty()) throw UsageError("run: --robots-external needs --robot-exe PATH");
    if (o.video || o.timelapse || o.overlay)
      throw UsageError("run: --robots-external makes no media (--video, --timelapse, --overlay)");
    o.robot_command.push_back(exe);
  } else if (!exe.empty() || !o.robot_command.empty() || !o.faults.empty()) {
    throw UsageError("run: --robot-exe, --robot-wrapper and --fault need --robots-external");
  }
  if (o.common.scenarios.size() != 1) throw UsageError("run: expected exactly one scenario file");
  if (o.common.out_dir.empty()) o.common.out_dir = "results/run";
  return o;
}

BatchOptions parse_batch(const std::vector<std::string>& args) {
  BatchOptions o;
  Args it(args);
  while (!it.done()) {
    const std::string a = it.next();
    if (a == "--trials")
      o.trials = parse_int(a, it.value(a), 1);
    else if (a == "-j" || a == "--jobs")
      o.jobs = parse_int(a, it.value(a), 1);
    else if (a.size() > 2 && a.rfind("-j", 0) == 0 && a[2] != '-')
      o.jobs = parse_int("-j", a.substr(2), 1);
    else if (a == "--timelapse-trials")
      o.timelapse_trials = parse_int(a, it.value(a), 0);
    else if (a == "--no-progress")
      o.progress_bar = false;
    else if (!it.common(a, o.common))
      throw UsageError("batch: unknown option '" + a + "'");
  }
  if (o.common.scenarios.empty()) throw UsageError("batch: expected one or more scenario files");
  if (o.common.out_dir.empty()) o.common.out_dir = "results";
  return o;
}

void check_trial_seeds(std::uint64_t base_seed, int last_trial, const std::string& scenario) {
  if (base_seed >
      std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(last_trial))
    throw UsageError(scenario + ": base seed " + std::to_string(base_seed) + " + trial " +
                     std::to_string(last_trial) +
                     " overflows 64 bits (the trial seed is base + index): use a smaller --seed");
}

sim::Scenario load(const std::string& path, const std::vector<sim::Override>& overrides) {
  return sim::load_scenario(path, overrides);
}

}  // namespace coop::cli
