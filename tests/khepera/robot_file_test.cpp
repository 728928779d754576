// The robot file: every key, the behaviour block (scenario keys), and errors with file/line/key.
#include "robot_file.hpp"

#include <gtest/gtest.h>

namespace coop {
namespace {

const char* kGood = R"(# a full robot file
robot_id: 2
key_file: keys/lab.key
observer_listen: 0.0.0.0:5600
observer_host: 192.168.1.10
peer_listen: 0.0.0.0:5601
peers: 192.168.1.21:5601, 192.168.1.23:5601   # two peers
log_file: run.log
tick_hz: 25
duration_s: 300
seed: 7
initial_state: ready_to_push
marker_rgb: 255, 0, 128
camera: off
watchdog_s: 0.5
behavior:
  d1d2_threshold_px: 40
  push_min_s: 5
  push_max_s: 8
  jerk_pulses: 6
)";

TEST(RobotFile, ParsesEveryKey) {
  const RobotFile rf = parse_robot_file(kGood, "good.robot");
  EXPECT_EQ(rf.robot_id, 2);
  EXPECT_EQ(rf.key_file, "keys/lab.key");
  EXPECT_EQ(rf.observer_host, "192.168.1.10");
  ASSERT_EQ(rf.peers.size(), 2u);
  EXPECT_EQ(rf.peers[1], "192.168.1.23:5601");
  EXPECT_EQ(rf.log_file, "run.log");
  EXPECT_EQ(rf.tick_hz, 25.0);
  EXPECT_EQ(rf.duration_s, 300.0);
  EXPECT_EQ(rf.seed, 7u);
  EXPECT_EQ(rf.initial_state, BehaviorState::kReadyToPush);
  EXPECT_EQ(rf.marker.r, 255);
  EXPECT_EQ(rf.marker.b, 128);
  EXPECT_FALSE(rf.camera);
  EXPECT_EQ(rf.watchdog_s, 0.5);
  EXPECT_EQ(rf.behavior.d1d2_threshold_px, 40.0);
  EXPECT_EQ(rf.behavior.push_max_s, 8.0);
  EXPECT_EQ(rf.behavior.jerk_pulses, 6);
  EXPECT_EQ(rf.behavior.align_push_s, BehaviorParams().align_push_s);  // untouched default
}

TEST(RobotFile, DefaultsAndRequiredKeys) {
  const RobotFile rf = parse_robot_file("robot_id: 0\nkey_file: k\n", "min.robot");
  EXPECT_EQ(rf.log_file, "coop-robot-0.log");
  EXPECT_EQ(rf.tick_hz, 50.0);
  EXPECT_EQ(rf.watchdog_s, 0.2);
  EXPECT_TRUE(rf.peers.empty());
  EXPECT_THROW(parse_robot_file("key_file: k\n", "x"), RobotFileError);
  EXPECT_THROW(parse_robot_file("robot_id: 1\n", "x"), RobotFileError);
}

struct BadCase {
  const char* text;
  int line;
  const char* key;
};

TEST(RobotFile, ErrorsNameFileLineAndKey) {
  const BadCase cases[] = {
      {"robot_id: 1\nkey_file: k\nspeed: 3\n", 3, "speed"},
      {"robot_id: one\n", 1, "robot_id"},
      {"robot_id: 70000\n", 1, "robot_id"},
      {"robot_id: 1\nrobot_id: 2\n", 2, "robot_id"},
      {"robot_id: 1\nkey_file: k\nbehavior:\n  d1d2_threshold_px: 9000\n", 4,
       "behavior.d1d2_threshold_px"},
      {"robot_id: 1\nkey_file: k\nbehavior:\n  no_such_param: 1\n", 4, "behavior.no_such_param"},
      {"robot_id: 1\nkey_file: k\nbehavior:\n  jerk_pulses: 2.5\n", 4, "behavior.jerk_pulses"},
      {"robot_id: 1\n  push_min_s: 3\n", 2, "push_min_s"},
      {"robot_id: 1\nkey_file: k\npeers: 1.2.3.4\n", 3, "peers"},
      {"robot_id: 1\nkey_file: k\nmarker_rgb: 1, 2\n", 3, "marker_rgb"},
      {"robot_id: 1\nkey_file: k\ninitial_state: dance\n", 3, "initial_state"},
      {"robot_id: 1\nkey_file: k\ntick_hz: 0\n", 3, "tick_hz"},
      {"robot_id: 1\nkey_file: k\nwatchdog_s: 0.01\n", 3, "watchdog_s"},
      {"robot_id: 1\nkey_file:\n", 2, "key_file"},
      {"robot_id: 1\njust words\n", 2, "just words"},
      {"robot_id: 1\nkey_file: k\nbehavior:\n  push_min_s: 9\n  push_max_s: 5\n", 0, "behavior"},
  };
  for (const BadCase& c : cases) {
    try {
      parse_robot_file(c.text, "lab.robot");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const RobotFileError& e) {
      EXPECT_EQ(e.file, "lab.robot");
      EXPECT_EQ(e.line, c.line) << c.text;
      EXPECT_EQ(e.key, c.key) << c.text;
      EXPECT_NE(std::string(e.what()).find("lab.robot"), std::string::npos);
    }
  }
}

TEST(RobotFile, MissingFileIsAnError) {
  EXPECT_THROW(load_robot_file("/nonexistent/x.robot"), RobotFileError);
}

}  // namespace
}  // namespace coop
