// What the simulator reads back from a robot's log: transitions and link counters.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "coop/trial/realtime_trial.hpp"

namespace {

using coop::BehaviorState;

// Lines as coop-robot writes them (tools/robot/main.cpp).
const char* kLog =
    "0.000 start robot 0 with libkhepera TEST DOUBLE\n"
    "0.001 REPOSITION -> STOPPED (observer stale)\n"
    "0.001 state STOPPED status INACTIVE observer age inf s [recv 0 ok 0 malformed 0 badkey 0 "
    "replayed 0 ignored 0] peers [recv 0 ok 0 malformed 0 badkey 0 replayed 0 ignored 0]\n"
    "0.051 STOPPED -> REPOSITION (observer fresh)\n"
    "0.151 READY TO PUSH -> COOPERATIVE PUSH (delta <= threshold (both))\n"
    "3.000 NOT A STATE -> SEARCH (x)\n"
    "20.051 safe stop (signal) after 401 ticks\n";

TEST(RobotLog, TransitionsWithTheirStimuliAndShiftedTimes) {
  const auto t = coop::trial::parse_robot_log_transitions(kLog, -0.5);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].from, BehaviorState::kReposition);
  EXPECT_EQ(t[0].to, BehaviorState::kStopped);
  EXPECT_NEAR(t[0].time_s, 0.001 - 0.5, 1e-12);
  EXPECT_EQ(t[0].stimulus, "observer stale");
  EXPECT_EQ(t[2].to, BehaviorState::kCooperativePush);
  EXPECT_EQ(t[2].stimulus, "delta <= threshold (both)");
}

TEST(RobotLog, LinkCounters) {
  const auto c =
      coop::trial::parse_link_counters("recv 5 ok 3 malformed 1 badkey 1 replayed 0 ignored 0");
  EXPECT_TRUE(c.parsed);
  EXPECT_EQ(c.received, 5u);
  EXPECT_EQ(c.accepted, 3u);
  EXPECT_EQ(c.unauthenticated, 1u);
  EXPECT_FALSE(coop::trial::parse_link_counters("recv 5 ok").parsed);
  EXPECT_FALSE(coop::trial::parse_link_counters("recv 5 bogus 3").parsed);
}

TEST(RealtimeReport, CleanShutdownNeedsEveryRobotStoppedSafely) {
  coop::trial::RealtimeReport r;
  EXPECT_FALSE(r.clean_shutdown());  // no robots: nothing shut down
  r.robots.resize(2);
  for (auto& b : r.robots) {
    b.exit_code = 0;
    b.safe_stop = true;
  }
  EXPECT_TRUE(r.clean_shutdown());
  EXPECT_TRUE(nlohmann::json::parse(coop::trial::realtime_report_json(r))["clean_shutdown"]);
  r.robots[1].exit_code = 3;  // the watchdog
  EXPECT_FALSE(r.clean_shutdown());
}

TEST(RealtimeReport, JsonIsValidWithAQuotedCommandAndCarriesLostDatagrams) {
  coop::trial::RealtimeReport r;
  r.robot_command = "qemu-arm \"/robots/my \\ robot\"";
  r.robots.resize(1);
  r.robots[0].peers.lost = 7;
  const nlohmann::json j = nlohmann::json::parse(coop::trial::realtime_report_json(r));
  EXPECT_EQ(j["robot_command"], r.robot_command);
  EXPECT_EQ(j["robots"][0]["peers"]["lost"], 7);
  EXPECT_FALSE(j["clean_shutdown"]);
}

}  // namespace
