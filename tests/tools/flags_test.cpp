// Every tool, given a garbled value, exits 2 and names the flag and the word it refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace {

struct Result {
  int exit_code = -1;
  std::string output;
};

Result run(const std::string& cmd) {
  Result r;
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) r.output += buf;
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

void expect_refused(const std::string& cmd, const std::string& flag, const std::string& word) {
  const Result r = run(cmd);
  EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.output;
  EXPECT_NE(r.output.find(flag), std::string::npos) << cmd << "\n" << r.output;
  EXPECT_NE(r.output.find("'" + word + "'"), std::string::npos) << cmd << "\n" << r.output;
  EXPECT_EQ(r.output.find("stoi"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("stod"), std::string::npos) << r.output;
}

TEST(ToolFlags, ObserveRefusesAGarbledFrameRate) {
  expect_refused(std::string(COOP_OBSERVE_BIN) + " --input x --fps 10x", "--fps", "10x");
  expect_refused(std::string(COOP_OBSERVE_BIN) + " --input x --max-frames 3.5", "--max-frames",
                 "3.5");
}

TEST(ToolFlags, RenderFrameRefusesAGarbledEye) {
  expect_refused(std::string(COOP_RENDER_FRAME_BIN) + " s.yaml --out f.png --eye x", "--eye", "x");
}

TEST(ToolFlags, CalibrateRefusesGarbledPatternAndOrigin) {
  const std::string base = std::string(COOP_CALIBRATE_BIN) + " --images d --out f.yaml";
  expect_refused(base + " --pattern 9x6x --square 0.02", "--pattern", "9x6x");
  expect_refused(base + " --pattern 9x6 --square 2cm", "--square", "2cm");
  expect_refused(base + " --pattern 9x6 --square 0.02 --floor-origin 1,2,3", "--floor-origin",
                 "1,2,3");
}

TEST(ToolFlags, WorldDemoAndCoopRefuseAGarbledSeed) {
  expect_refused(std::string(COOP_WORLD_DEMO_BIN) + " --seed 1e3", "--seed", "1e3");
  expect_refused(std::string(COOP_BIN) + " batch s.yaml --seed 12x", "--seed", "12x");
  expect_refused(std::string(COOP_BIN) + " batch s.yaml -j two", "-j", "two");
}

TEST(ToolFlags, RobotRefusesAnUnknownOption) {
  const Result r = run(std::string(COOP_ROBOT_BIN) + " --fps 3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--fps"), std::string::npos) << r.output;
}

}  // namespace
