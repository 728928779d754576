// coop: the researcher's command-line tool. Runs one trial, runs a batch of trials over
// worker processes, and re-makes the tables and plots of a results folder.
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli.hpp"

namespace {

const char kUsage[] =
    "usage:\n"
    "  coop run SCENARIO [--seed N] [--trial K] [--set key=value ...] [--out DIR]\n"
    "                    [--video] [--timelapse] [--overlay] [--quiet]\n"
    "  coop run SCENARIO --robots-external --robot-exe COOP_ROBOT [--robot-wrapper CMD]\n"
    "                    [--pace X] [--rt-priority N] [--robot-watchdog-s S]\n"
    "                    [--fault observer|frame|i2c:START_S:DURATION_S]\n"
    "  coop batch SCENARIO... [--trials N] [--seed N] [--set key=value ...] [-j N] [--out DIR]\n"
    "                    [--timelapse-trials M] [--no-progress]\n"
    "  coop summarize DIR\n"
    "\n"
    "The trial seed is the base seed (--seed, default the scenario's experiment.seed) plus the\n"
    "trial index, so `coop run S --trial K` repeats trial K of `coop batch S`.\n"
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

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  const std::string cmd = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (cmd == "run") return coop::cli::cmd_run(coop::cli::parse_run(rest));
    if (cmd == "batch")
      return coop::cli::cmd_batch(coop::cli::parse_batch(rest), self_exe(argv[0]));
    if (cmd == "summarize" || cmd == "summarise") {
      if (rest.size() != 1) throw coop::cli::UsageError("summarize: expected one results folder");
      return coop::cli::cmd_summarize(rest[0]);
    }
    throw coop::cli::UsageError("unknown command '" + cmd + "'");
  } catch (const coop::cli::UsageError& e) {
    std::fprintf(stderr, "coop: %s\n\n%s", e.what(), kUsage);
    return 2;
  } catch (const coop::sim::ScenarioError& e) {
    std::fprintf(stderr, "coop: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coop: error: %s\n", e.what());
    return 1;
  }
}
