// The exit codes every coop tool uses (README "Exit codes") and its --version text. C++14: the
// robot program includes it too.
#pragma once

#include <string>

#include "coop/version.hpp"

namespace coop {
namespace tool {

/// One table for every tool, so a script can tell success from failure from a broken run.
enum ExitCode : int {
  kExitOk = 0,            ///< everything succeeded (every trial reached its goal)
  kExitFailed = 1,        ///< the work ran but did not succeed (a trial failed or timed out)
  kExitUsage = 2,         ///< bad command line or bad input file (scenario, robot file, ...)
  kExitInternal = 3,      ///< a worker crashed, or another internal error
  kExitInterrupted = 130  ///< stopped by SIGINT or SIGTERM
};

/// The table as --help prints it.
constexpr const char* kExitCodesHelp =
    "exit codes: 0 success (every trial succeeded); 1 the run finished but something failed\n"
    "  (a trial timed out or failed, trials missing); 2 usage or input error (bad option,\n"
    "  scenario or file); 3 a worker crashed or another internal error; 130 interrupted\n"
    "  (SIGINT/SIGTERM: finished results are kept).\n";

/// "NAME VERSION" for --version; VERSION is git describe of the source tree at build time.
inline std::string version_line(const char* name) {
  return std::string(name) + " " + COOP_VERSION;
}

}  // namespace tool
}  // namespace coop
