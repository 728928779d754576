// Hostile inputs (issue 16): values no lab could have, rates that cannot be scheduled, poses
// that collide, empty files, tabs. Each is an error naming file, line and key; none reaches the
// simulator. Also: docs/scenarios.md's range table is the loader's table.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "coop/sim/key_ranges.hpp"
#include "coop/sim/scenario_loader.hpp"

namespace coop::sim {
namespace {

// Loads `yaml` (extending the shipped arena if `extends` is set), expecting an error at `line`
// on `key_path` whose message contains `text`.
void expect_error(const std::string& yaml, int line, const std::string& key_path,
                  const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    load_scenario_text(yaml, "t.yaml", overrides);
    ADD_FAILURE() << "no error; expected " << key_path << ": " << text;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key_path(), key_path) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(Hostile, ImplausibleNumbersAreOutOfRange) {
  // Each of these crashed Box2D, hung the metrics or ran a trial that could never succeed.
  expect_error("box:\n  mass_kg: 1e308\n", 2, "box.mass_kg", "must be in [0.01, 100] kg");
  expect_error("box:\n  mass_kg: 1e39\n", 2, "box.mass_kg", "out of range");
  expect_error("robot_model:\n  mass_kg: 1e308\n", 2, "robot_model.mass_kg", "out of range");
  expect_error("robot_model:\n  max_drive_force_n: 1e308\n", 2, "robot_model.max_drive_force_n",
               "out of range");
  expect_error("box:\n  width_m: 1e-50\n", 2, "box.width_m", "out of range");
  expect_error("robot_model:\n  body_radius_m: 1e-40\n", 2, "robot_model.body_radius_m",
               "out of range");
  expect_error("experiment:\n  metrics_sample_s: 1e-300\n", 2, "experiment.metrics_sample_s",
               "out of range");
  expect_error("timing:\n  physics_hz: 1\n", 2, "timing.physics_hz", "must be in [10, 10000] Hz");
  expect_error("overhead:\n  intrinsics: {width_px: 16384, height_px: 16384}\n", 2,
               "overhead.intrinsics.width_px", "out of range");
  expect_error("link:\n  loss: 1\n", 2, "link.loss", "must be in [0, 0.95]");
  expect_error("experiment:\n  observer_outage: {start_s: -1}\n", 2,
               "experiment.observer_outage.start_s", "must be in [0, 86400] s");
  expect_error("experiment:\n  observer_outage: {start_s: 30, duration_s: 0}\n", 2,
               "experiment.observer_outage.duration_s", "out of range");
  expect_error("experiment:\n  observer_outage: {begin_s: 30}\n", 2,
               "experiment.observer_outage.begin_s", "unknown key");
  // Ranges of a [min, max] value: each end against the table.
  expect_error("experiment:\n  randomise:\n    floor:\n      patch_mu: [0.1, 50]\n", 4,
               "experiment.randomise.floor.patch_mu.1", "out of range");
}

TEST(Hostile, FuzzFindings) {
  // A robot-colour key that is no id (here with a dot and a non-ASCII byte) is an error at the
  // key, not a range-table lookup of a path nobody wrote (found by fuzz_scenario, 451,746 runs).
  expect_error("observer:\n  robot_colours:\n    1.\xe1x: {h_min: 105}\n", 3,
               "observer.robot_colours.1.\xe1x", "expected a whole number");
}

TEST(Hostile, CrossKeyChecks) {
  expect_error("timing:\n  physics_hz: 50\n  control_hz: 60\n", 3, "timing.control_hz",
               "exceeds the physics rate 50 Hz");
  expect_error("timing:\n  physics_hz: 20\nobserver:\n  rate_hz: 30\n", 4, "observer.rate_hz",
               "exceeds the physics rate");
  expect_error("experiment:\n  metrics_sample_s: 0.005\n", 2, "experiment.metrics_sample_s",
               "shorter than one physics step (0.01 s)");
  // 4K UHD is the largest overhead image (its buffers: about 200 MB).
  EXPECT_NO_THROW(
      load_scenario_text("overhead: {intrinsics: {width_px: 3840, height_px: 2160}}\n", "t.yaml"));
  expect_error("overhead:\n  intrinsics: {width_px: 7680, height_px: 4320}\n", 2,
               "overhead.intrinsics.width_px", "more than 3840 × 2160");
  expect_error("eye:\n  width_px: 1280\n  height_px: 1280\n", 2, "eye.width_px",
               "more than 1280 × 960");
  expect_error("robots: []\n", 1, "robots", "needs at least one robot");
}

TEST(Hostile, EmptyDocumentsAndTabsHaveTheirOwnMessages) {
  for (const char* text : {"", "\n\n", "# only a comment\n  # and another\n"}) {
    try {
      load_scenario_text(text, "empty.yaml");
      ADD_FAILURE() << "no error for '" << text << "'";
    } catch (const ScenarioError& e) {
      EXPECT_STREQ(e.what(),
                   "empty.yaml: the scenario is empty: no keys at all (an empty file, or only "
                   "comments)");
    }
  }
  // Line 3 starts with a tab.
  expect_error("box:\n  mass_kg: 0.3\n\tlength_m: 0.8\n", 3, "", "a tab in the indentation");
}

// The shipped arena and Experiment A's box, with robots placed by hand (no docking rule).
std::string by_hand(const std::string& robots) {
  return "extends: scenarios/arena1.yaml\nbox:\n  pose: {x_m: 1.829, y_m: 0.25, theta_deg: 0}\n"
         "experiment:\n  randomise: {dock_robots_behind_box: false}\nrobots:\n" +
         robots;
}

TEST(Hostile, HandPlacedPosesThatCollideNameTheirLine) {
  // Exp A's robots as shipped before: 4.82 cm from the wall, under the 5 cm clearance.
  expect_error(by_hand("  - pose: {x_m: 1.549, y_m: 0.1186, theta_deg: 90}\n"), 7, "robots.0.pose",
               "too near the wall (clearance 5 cm, distance 4.82 cm)");
  expect_error(by_hand("  - pose: {x_m: 0.05, y_m: 1.5, theta_deg: 90}\n"), 7, "robots.0.pose",
               "inside the wall (clearance 5 cm, distance 0 cm)");
  expect_error(by_hand("  - pose: {x_m: 1.829, y_m: 0.25, theta_deg: 90}\n"), 7, "robots.0.pose",
               "inside the box");
  // Two robots 10 cm apart overlap (each is 14 cm across): robot 1 names robot 0.
  expect_error(by_hand("  - pose: {x_m: 1.0, y_m: 1.5, theta_deg: 90}\n"
                       "  - pose: {x_m: 1.1, y_m: 1.5, theta_deg: 90}\n"),
               8, "robots.1.pose", "overlaps robots.0");
  // The goal on the box.
  expect_error(
      "extends: scenarios/arena1.yaml\nbox:\n  pose: {x_m: 1.829, y_m: 1.0, theta_deg: 0}\n"
      "goal:\n  pose: {x_m: 1.9, y_m: 1.05, theta_deg: 0}\n",
      5, "goal.pose", "on the box (clearance 5 cm, distance 0 cm)");
  // A robot docked against the box by hand is allowed (A–D's start).
  EXPECT_NO_THROW(load_scenario_text(
      by_hand("  - pose: {x_m: 1.549, y_m: 0.1206, theta_deg: 90}\n"), "t.yaml"));
  // With the docking rule the file's robot poses are not used, so not checked.
  EXPECT_NO_THROW(load_scenario_text(
      "extends: scenarios/arena1.yaml\nrobots:\n  - pose: {x_m: 0.01, y_m: 0.01}\n"
      "experiment:\n  randomise: {dock_robots_behind_box: true}\n",
      "t.yaml"));
}

TEST(Hostile, ShippedHandPosesKeepTheClearance) {
  // Every shipped experiment also loads with its robots where the file puts them.
  for (const auto& entry : std::filesystem::directory_iterator("scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(
        load_scenario(entry.path().string(),
                      {parse_override("experiment.randomise.dock_robots_behind_box=false")}));
  }
}

TEST(Hostile, EveryRangeRowIsPlausible) {
  for (const KeyRange& r : scenario_key_ranges()) {
    SCOPED_TRACE(r.key);
    EXPECT_LT(r.lo, r.hi);
    EXPECT_LE(r.hi, 1e6);  // no "any finite number": every key has a physical bound
    EXPECT_GT(r.lo, -1e6);
    EXPECT_FALSE(r.why.empty());
    EXPECT_EQ(find_key_range(r.key), &r) << "an earlier row shadows it";
  }
  EXPECT_NE(find_key_range("robots.3.pose.x_m"), nullptr);
  EXPECT_EQ(find_key_range("robots.3.pose"), nullptr);
}

// docs/scenarios.md holds the table between two markers. On a mismatch the test writes the
// corrected page into its temporary folder and names it.
TEST(Hostile, DocsRangeTableIsTheLoadersTable) {
  const std::string path = "docs/scenarios.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream buf;
  buf << in.rdbuf();
  std::string doc = buf.str();
  const std::string begin = "<!-- ranges: generated from sim/scenario/src/key_ranges.cpp -->\n";
  const std::string end = "<!-- ranges: end -->";
  const std::size_t b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << "no '" << begin << "' in " << path;
  ASSERT_NE(e, std::string::npos);
  const std::string table = key_ranges_markdown();
  const std::string shown = doc.substr(b + begin.size(), e - b - begin.size());
  if (shown == table) return;
  doc.replace(b + begin.size(), e - b - begin.size(), table);
  const std::string fixed = testing::TempDir() + "scenarios.md";
  std::ofstream(fixed) << doc;
  ADD_FAILURE() << path << "'s range table is not the loader's: cp " << fixed << " " << path;
}

}  // namespace
}  // namespace coop::sim
