// Robot processes are spawned with their environment and output file, and always reaped.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <fstream>
#include <sstream>

#include "../scenario/temp_files.hpp"
#include "coop/robot_link/processes.hpp"

namespace {

using coop::robot_link::ProcessGroup;
using coop::robot_link::ProcessSpec;

bool reaped(pid_t pid) {
  return ::waitpid(pid, nullptr, WNOHANG) < 0 && errno == ECHILD;
}

void wait_all(ProcessGroup& g) {
  for (int i = 0; i < 2000 && !g.reap(); ++i) ::usleep(5000);
}

TEST(ProcessGroup, PassesEnvironmentAndCapturesOutput) {
  coop::sim::testing::TempFiles files;
  ProcessGroup g;
  ProcessSpec s;
  s.argv = {"sh", "-c", "echo robot $COOP_SIM_ROBOT; test \"$COOP_SIM_ROBOT\" = 4"};
  s.env = {{"COOP_SIM_ROBOT", "4"}};
  s.output_file = files.path("out.txt");
  g.spawn(s);
  wait_all(g);
  EXPECT_EQ(g.exit_code(0), 0);
  std::ifstream f(files.path("out.txt"));
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "robot 4");
}

TEST(ProcessGroup, ReportsExitCodesAndMissingPrograms) {
  ProcessGroup g;
  g.spawn(ProcessSpec{{"sh", "-c", "exit 3"}, {}, ""});
  g.spawn(ProcessSpec{{"/nonexistent/coop-robot"}, {}, "/dev/null"});
  wait_all(g);
  EXPECT_EQ(g.exit_code(0), 3);
  EXPECT_EQ(g.exit_code(1), 127);
}

TEST(ProcessGroup, TerminateStopsAndReapsEveryChild) {
  coop::sim::testing::TempFiles files;
  const std::string ready = files.path("ready");
  ProcessGroup g;
  g.spawn(ProcessSpec{{"sleep", "30"}, {}, ""});
  // One that ignores SIGTERM (it says when its trap is set): killed after the grace period.
  g.spawn(ProcessSpec{{"sh", "-c", "trap '' TERM; : > \"$0\"; exec sleep 30", ready}, {}, ""});
  const pid_t a = g.pid(0), b = g.pid(1);
  for (int i = 0; i < 2000 && !std::ifstream(ready); ++i) ::usleep(5000);
  ASSERT_TRUE(std::ifstream(ready).good());
  EXPECT_FALSE(g.reap());
  g.terminate_all(0.5);
  EXPECT_EQ(g.exit_code(0), 128 + SIGTERM);
  EXPECT_EQ(g.exit_code(1), 128 + SIGKILL);
  EXPECT_TRUE(reaped(a));
  EXPECT_TRUE(reaped(b));
}

TEST(ProcessGroup, DestructorReapsChildrenLeftRunning) {
  pid_t pid = -1;
  {
    ProcessGroup g;
    g.spawn(ProcessSpec{{"sleep", "30"}, {}, ""});
    pid = g.pid(0);
  }
  EXPECT_TRUE(reaped(pid));
  EXPECT_NE(::kill(pid, 0), 0);
}

}  // namespace
