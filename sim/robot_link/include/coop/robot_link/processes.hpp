// The robot processes of a simulated trial: spawned, watched, and always reaped.
//
// Each child gets PR_SET_PDEATHSIG(SIGTERM), so even a simulator killed with SIGKILL leaves no
// robot running; the destructor terminates (SIGTERM, then SIGKILL after a grace period) and
// reaps every child still alive, so every other way out of the simulator does too.
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace coop::robot_link {

struct ProcessSpec {
  std::vector<std::string> argv;  ///< argv[0] is the program (found on PATH if it has no '/')
  std::vector<std::pair<std::string, std::string>> env;  ///< added to this process's environment
  std::string output_file;                               ///< stdout and stderr go here (appended)
};

class ProcessGroup {
 public:
  ProcessGroup() = default;
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  /// Starts a child; returns its index. Throws std::runtime_error if fork fails.
  int spawn(const ProcessSpec& spec);
  /// Reaps children that have exited (never blocks). True if every child has exited.
  bool reap();
  /// True if child `index` has exited.
  bool exited(int index) const { return children_.at(index).exited; }
  /// Exit status of child `index`: its exit code, 128 + signal if killed, −1 while running.
  int exit_code(int index) const { return children_.at(index).code; }
  pid_t pid(int index) const { return children_.at(index).pid; }
  int size() const { return static_cast<int>(children_.size()); }
  /// Sends `signal` to every running child.
  void signal_all(int signal);
  /// SIGTERM, wait up to `grace_s` (calling `wait_step`, e.g. to keep serving
  /// the robots while they stop, between checks; else sleeping 10 ms), then SIGKILL and reap.
  void terminate_all(double grace_s, const std::function<void()>& wait_step = {});

 private:
  struct Child {
    pid_t pid = -1;
    bool exited = false;
    int code = -1;
  };
  std::vector<Child> children_;
};

}  // namespace coop::robot_link
