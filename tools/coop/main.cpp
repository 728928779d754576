// coop: the researcher's command-line tool. Runs one trial, runs a batch of trials over
// worker processes (or as a Slurm job array), sweeps a parameter grid, and re-makes the tables,
// plots and HTML report of a results folder.
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli.hpp"
#include "coop_tool.hpp"

namespace {

const char kUsage[] =
    "usage:\n"
    "  coop run SCENARIO [--seed N] [--trial K] [--set key=value ...] [--out DIR]\n"
    "                    [--video] [--timelapse] [--overlay] [--quiet]\n"
    "  coop run SCENARIO --robots-external --robot-exe COOP_ROBOT [--robot-wrapper CMD]\n"
    "                    [--pace X] [--rt-priority N] [--robot-watchdog-s S]\n"
    "                    [--fault observer|frame|i2c:START_S:DURATION_S]\n"
    "  coop batch SCENARIO... [--trials N] [--seed N] [--set key=value ...] [-j N] [--out DIR]\n"
    "                    [--timelapse-trials M] [--no-progress] [--force | --fresh]\n"
    "                    [--slurm [--partition P] [--time T] [--chunk K] [--dry-run]]\n"
    "  coop sweep SCENARIO --grid key=v1,v2,... [--grid k1,k2=a1:a2,b1:b2 ...] [--seeds S1,S2]\n"
    "                    [--trials N] [batch options]\n"
    "  coop summarize DIR      (a batch or sweep folder: tables, plots, report.html)\n"
    "  coop report DIR         (report.html only)\n"
    "  coop --version | --help\n"
    "\n"
    "The trial seed is the base seed (--seed, default the scenario's experiment.seed) plus the\n"
    "trial index, so `coop run S --trial K` repeats trial K of `coop batch S`.\n"
    "A batch into a folder that holds finished trials of the same scenario files, --set\n"
    "overrides, seeds and version resumes: those trials are skipped. Records of another\n"
    "scenario, version or seed are refused unless --fresh (delete them) or --force (keep them).\n"
    "Without --out, a new folder results/<command>-<date>-<time> is made.\n"
    "--robots-external runs the robot programs (coop-robot built with\n"
    "-DCOOP_LIBKHEPERA_IMPL=sim) as processes, the world paced to the wall clock: see\n"
    "docs/khepera4.md. See docs/experiments.md.\n";

// The path of this executable, so `batch` can start workers of the same build.
std::string self_exe(const char* argv0) {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) return std::string(buf, static_cast<std::size_t>(n));
  return argv0;
}

std::string one_folder(const std::string& cmd, const std::vector<std::string>& rest) {
  if (rest.size() != 1) throw coop::cli::UsageError(cmd + ": expected one results folder");
  return rest[0];
}

}  // namespace

int main(int argc, char** argv) {
  namespace tool = coop::tool;
  const std::vector<std::string> args(argv + 1, argv + argc);
  coop::cli::g_command_line.assign(argv, argv + argc);
  if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    std::fputs(tool::kExitCodesHelp, args.empty() ? stderr : stdout);
    return args.empty() ? tool::kExitUsage : tool::kExitOk;
  }
  if (args[0] == "--version") {
    std::printf("%s\n", tool::version_line("coop").c_str());
    return tool::kExitOk;
  }
  const std::string cmd = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    using namespace coop::cli;
    if (cmd == "run") return cmd_run(parse_run(rest));
    if (cmd == "batch") return cmd_batch(parse_batch(rest), self_exe(argv[0]));
    if (cmd == "sweep") return cmd_sweep(parse_sweep(rest), self_exe(argv[0]));
    if (cmd == "summarize" || cmd == "summarise") return cmd_summarize(one_folder(cmd, rest));
    if (cmd == "report") return cmd_report(one_folder(cmd, rest));
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const coop::cli::UsageError& e) {
    std::fprintf(stderr, "coop: %s\n\n%s", e.what(), kUsage);
    return tool::kExitUsage;
  } catch (const coop::cli::InputError& e) {
    std::fprintf(stderr, "coop: %s\n", e.what());
    return tool::kExitUsage;
  } catch (const coop::sim::ScenarioError& e) {
    std::fprintf(stderr, "coop: %s\n", e.what());
    return tool::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coop: error: %s\n", e.what());
    return tool::kExitInternal;
  }
}
