#include <ctime>
#include <limits>

#include "cli.hpp"
#include "coop_args.hpp"

namespace coop::cli {
namespace {

using tool::parse_positive;
using tool::parse_u64;

int parse_int(const std::string& opt, const std::string& v, int min) {
  return static_cast<int>(tool::parse_integer(opt, v, min, 1000000));
}

// Walks argv; handles the options every command shares. Returns false if `a` is not one.
class Args : public tool::Args {
 public:
  using tool::Args::Args;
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
  if (o.common.out_dir.empty()) o.common.out_dir = "results/run-" + timestamp();
  return o;
}

namespace {

// The options of `batch` that `sweep` shares; false if `a` is none of them.
bool batch_option(const std::string& a, Args& it, BatchOptions& o) {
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
  else if (a == "--force")
    o.force = true;
  else if (a == "--fresh")
    o.fresh = true;
  else if (a == "--slurm")
    o.slurm.enabled = true;
  else if (a == "--partition")
    o.slurm.partition = it.value(a);
  else if (a == "--time")
    o.slurm.time = it.value(a);
  else if (a == "--dry-run")
    o.slurm.dry_run = true;
  else if (a == "--chunk")
    o.slurm.chunk = parse_int(a, it.value(a), 1);
  else
    return it.common(a, o.common);
  return true;
}

void check_batch(const std::string& cmd, BatchOptions& o) {
  if (o.force && o.fresh) throw UsageError(cmd + ": give --force or --fresh, not both");
  const bool slurm_only =
      !o.slurm.partition.empty() || !o.slurm.time.empty() || o.slurm.dry_run || o.slurm.chunk != 1;
  if (slurm_only && !o.slurm.enabled)
    throw UsageError(cmd + ": --partition, --time, --dry-run and --chunk need --slurm");
  if (o.common.out_dir.empty()) o.common.out_dir = "results/" + cmd + "-" + timestamp();
}

}  // namespace

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

BatchOptions parse_batch(const std::vector<std::string>& args) {
  BatchOptions o;
  Args it(args);
  while (!it.done()) {
    const std::string a = it.next();
    if (!batch_option(a, it, o)) throw UsageError("batch: unknown option '" + a + "'");
  }
  if (o.common.scenarios.empty()) throw UsageError("batch: expected one or more scenario files");
  check_batch("batch", o);
  return o;
}

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out(1);
  for (char c : text) {
    if (c == sep)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

// "key=v1,v2" or, for keys that move together, "k1,k2=a1:a2,b1:b2".
SweepOptions::Axis parse_grid(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw UsageError("--grid: expected key=v1,v2,... (or k1,k2=a1:a2,b1:b2), got '" + text + "'");
  SweepOptions::Axis axis;
  axis.keys = split(text.substr(0, eq), ',');
  for (const std::string& point : split(text.substr(eq + 1), ',')) {
    std::vector<std::string> values =
        axis.keys.size() == 1 ? std::vector<std::string>{point} : split(point, ':');
    if (values.size() != axis.keys.size())
      throw UsageError("--grid: '" + point + "' needs " + std::to_string(axis.keys.size()) +
                       " values separated by ':' (one per key) in '" + text + "'");
    for (const std::string& v : values)
      if (v.empty()) throw UsageError("--grid: an empty value in '" + text + "'");
    axis.values.push_back(values);
  }
  for (const std::string& k : axis.keys)
    if (k.empty()) throw UsageError("--grid: an empty key in '" + text + "'");
  return axis;
}

}  // namespace

SweepOptions parse_sweep(const std::vector<std::string>& args) {
  SweepOptions o;
  Args it(args);
  while (!it.done()) {
    const std::string a = it.next();
    if (a == "--grid") {
      o.axes.push_back(parse_grid(it.value(a)));
    } else if (a == "--seeds") {
      for (const std::string& s : split(it.value(a), ',')) o.seeds.push_back(parse_u64(a, s));
    } else if (!batch_option(a, it, o.batch)) {
      throw UsageError("sweep: unknown option '" + a + "'");
    }
  }
  if (o.batch.common.scenarios.size() != 1)
    throw UsageError("sweep: expected exactly one scenario file");
  if (o.axes.empty()) throw UsageError("sweep: expected at least one --grid key=v1,v2,...");
  if (o.batch.common.seed && !o.seeds.empty()) throw UsageError("sweep: give --seed or --seeds");
  if (o.batch.common.seed) o.seeds.push_back(*o.batch.common.seed);
  check_batch("sweep", o.batch);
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
