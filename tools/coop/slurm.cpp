// `--slurm`: the trials a batch (or every point of a sweep) still needs, as an sbatch job array
// — one array task per trial, or per chunk of --chunk trials — each running the very worker
// command a local batch runs, into the same (shared) results folder; then one merge job,
// dependent on the arrays, runs `coop summarize`. Resuming works as locally: a re-submit queues
// only the trials that have no finished record.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "campaign.hpp"
#include "cli.hpp"
#include "coop/trial/trial.hpp"
#include "coop_tool.hpp"

namespace coop::cli {
namespace {

namespace fs = std::filesystem;

std::string header(const std::string& name, const SlurmOptions& s, const std::string& output) {
  std::ostringstream o;
  o << "#!/bin/bash\n#SBATCH --job-name=" << name
    << "\n#SBATCH --chdir=" << shell_quote(fs::current_path().string())
    << "\n#SBATCH --output=" << shell_quote(output)
    << "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  if (!s.partition.empty()) o << "#SBATCH --partition=" << s.partition << '\n';
  if (!s.time.empty()) o << "#SBATCH --time=" << s.time << '\n';
  return o.str();
}

// One array task per chunk of jobs (over every batch); a worker's exit 0 (success) or 1 (the
// trial timed out) is a task that did its work; anything else fails the task (its trial has
// no record and a re-submit runs it again).
std::string array_script(const std::vector<std::pair<BatchOptions, BatchPlan>>& batches,
                         const SlurmOptions& s, const std::string& exe, const std::string& dir,
                         int& tasks) {
  std::ostringstream cases;
  int in_task = 0;
  tasks = 0;
  for (const auto& [b, plan] : batches)
    for (const Job& job : plan.jobs) {
      if (in_task == 0) cases << "  " << tasks << ")\n";
      const std::string log = trial::trial_stem(b.common.out_dir, job.label, job.trial) + ".log";
      cases << "    trial " << shell_quote(log) << ' ' << shell_command(worker_args(exe, job, b))
            << '\n';
      if (++in_task == s.chunk) {
        cases << "    ;;\n";
        in_task = 0;
        ++tasks;
      }
    }
  if (in_task) {
    cases << "    ;;\n";
    ++tasks;
  }
  std::ostringstream o;
  o << header("coop-trials", s, (fs::absolute(dir) / "slurm" / "%A_%a.out").string())
    << "#SBATCH --array=0-" << tasks - 1 << "\n"
    << "# Written by " << tool::version_line("coop") << ": " << shell_command(g_command_line)
    << "\nset -u\nstatus=0\n"
       "trial() {\n  log=$1; shift\n  mkdir -p \"$(dirname \"$log\")\"\n"
       "  \"$@\" >\"$log\" 2>&1\n  rc=$?\n"
       "  if [ $rc -ne 0 ] && [ $rc -ne 1 ]; then echo \"coop: $* exited with $rc\" >&2; "
       "status=$rc; fi\n}\n"
       "case \"$SLURM_ARRAY_TASK_ID\" in\n"
    << cases.str()
    << "  *) echo \"coop: no array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\nesac\n"
    << "exit $status\n";
  return o.str();
}

std::string merge_script(const SlurmOptions& s, const std::string& exe, const std::string& dir) {
  return header("coop-merge", s, (fs::absolute(dir) / "slurm" / "merge_%j.out").string()) +
         shell_quote(exe) + " summarize " + shell_quote(dir) + "\n";
}

// Runs a command, returns its stdout (trailing newline removed); throws if it fails.
std::string capture(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run: " + cmd);
  std::string out;
  char buf[512];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int rc = pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  if (rc != 0)
    throw std::runtime_error(cmd + " failed (status " + std::to_string(rc) + "): " + out);
  return out;
}

}  // namespace

int submit_slurm(const std::vector<std::pair<BatchOptions, BatchPlan>>& batches,
                 const SlurmOptions& s, const std::string& exe, const std::string& dir) {
  std::size_t todo = 0;
  for (const auto& [b, plan] : batches) todo += plan.jobs.size();
  if (todo == 0) {
    std::fprintf(stderr, "coop: every trial already has a record: nothing to submit\n");
    if (s.dry_run) return tool::kExitOk;
    return cmd_summarize(dir);
  }
  int tasks = 0;
  const std::string array = array_script(batches, s, exe, dir, tasks);
  const std::string merge = merge_script(s, exe, dir);
  if (s.dry_run) {
    std::printf("# --- job array: %zu trials in %d array tasks (sbatch)\n%s", todo, tasks,
                array.c_str());
    std::printf("# --- merge job (sbatch --dependency=afterany:<array job>)\n%s", merge.c_str());
    return tool::kExitOk;
  }
  const fs::path sdir = fs::path(dir) / "slurm";
  fs::create_directories(sdir);
  for (const auto& [b, plan] : batches)
    fs::create_directories(fs::path(b.common.out_dir) / "plots");
  const std::string stamp = timestamp() + "-" + std::to_string(getpid());
  const std::string array_path = (sdir / ("array-" + stamp + ".sh")).string();
  const std::string merge_path = (sdir / ("merge-" + stamp + ".sh")).string();
  trial::write_file_atomic(array_path, array);
  trial::write_file_atomic(merge_path, merge);
  const std::string job = capture("sbatch --parsable " + shell_quote(array_path));
  const std::string array_id = job.substr(0, job.find(';'));
  const std::string merged = capture("sbatch --parsable --dependency=afterany:" + array_id + " " +
                                     shell_quote(merge_path));
  std::printf("submitted array job %s (%zu trials, %d tasks) and merge job %s\n", array_id.c_str(),
              todo, tasks, merged.substr(0, merged.find(';')).c_str());
  std::printf(
      "when they are done: %s/summary.md and report.html (or run `coop summarize %s`); "
      "submitting the same command again queues only the trials still missing\n",
      dir.c_str(), dir.c_str());
  return tool::kExitOk;
}

}  // namespace coop::cli
