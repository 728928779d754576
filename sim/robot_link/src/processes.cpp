#include "coop/robot_link/processes.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace coop::robot_link {
namespace {

// argv and envp as the exec call wants them, built before fork (the child may only call
// async-signal-safe functions: the simulator has OSMesa's threads).
struct ExecArgs {
  std::vector<std::string> strings_argv, strings_env;
  std::vector<char*> argv, envp;
};

ExecArgs exec_args(const ProcessSpec& spec) {
  ExecArgs a;
  a.strings_argv = spec.argv;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string kv = *e;
    bool replaced = false;
    for (const auto& [k, v] : spec.env) replaced |= kv.rfind(k + "=", 0) == 0;
    if (!replaced) a.strings_env.push_back(kv);
  }
  for (const auto& [k, v] : spec.env) a.strings_env.push_back(k + "=" + v);
  for (std::string& s : a.strings_argv) a.argv.push_back(s.data());
  a.argv.push_back(nullptr);
  for (std::string& s : a.strings_env) a.envp.push_back(s.data());
  a.envp.push_back(nullptr);
  return a;
}

int decode_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

ProcessGroup::~ProcessGroup() {
  terminate_all(2.0);
}

int ProcessGroup::spawn(const ProcessSpec& spec) {
  if (spec.argv.empty()) throw std::invalid_argument("spawn: empty command");
  ExecArgs a = exec_args(spec);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // A robot must never outlive its simulator: SIGTERM makes it stop safely.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    if (!spec.output_file.empty()) {
      const int fd = ::open(spec.output_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::close(fd);
      }
    }
    ::execvpe(a.argv[0], a.argv.data(), a.envp.data());
    static const char msg[] = "coop: cannot execute the robot program\n";
    (void)!::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  children_.push_back(Child{pid, false, -1});
  return static_cast<int>(children_.size()) - 1;
}

bool ProcessGroup::reap() {
  bool all = true;
  for (Child& c : children_) {
    if (c.exited) continue;
    int status = 0;
    const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) {
      c.exited = true;
      c.code = decode_status(status);
    } else if (r < 0 && errno == ECHILD) {
      c.exited = true;  // reaped elsewhere; the code is unknown
    } else {
      all = false;
    }
  }
  return all;
}

void ProcessGroup::signal_all(int signal) {
  for (const Child& c : children_)
    if (!c.exited) ::kill(c.pid, signal);
}

void ProcessGroup::terminate_all(double grace_s, const std::function<void()>& wait_step) {
  if (reap()) return;
  signal_all(SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  while (!reap() && std::chrono::steady_clock::now() < until) {
    if (wait_step)
      wait_step();
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (reap()) return;
  signal_all(SIGKILL);
  for (Child& c : children_) {
    if (c.exited) continue;
    int status = 0;
    if (::waitpid(c.pid, &status, 0) == c.pid) c.code = decode_status(status);
    c.exited = true;
  }
}

}  // namespace coop::robot_link
