// Every kind of scenario error names the right file, line and key path. The YAML is written
// inline; a raw string's first line is line 1 of the "file".
#include <gtest/gtest.h>

#include <functional>

#include "coop/sim/scenario_loader.hpp"
#include "temp_files.hpp"

namespace coop::sim {
namespace {

using testing::TempFiles;

// Runs `load`, expecting a ScenarioError with these fields and `text` in its message
// (key path "*": any).
void expect_error(const std::function<void()>& load, const std::string& file, int line,
                  const std::string& key_path, const std::string& text) {
  try {
    load();
    ADD_FAILURE() << "no error; expected " << key_path << ": " << text;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), file) << what;
    EXPECT_EQ(e.line(), line) << what;
    if (key_path != "*") {
      EXPECT_EQ(e.key_path(), key_path) << what;
    }
    EXPECT_NE(what.find(text), std::string::npos) << what;
    // file:line:column: key.path: message
    if (line > 0) {
      EXPECT_EQ(what.rfind(file + ":" + std::to_string(line) + ":", 0), 0u) << what;
    }
  }
}

void expect_text_error(const std::string& yaml, int line, const std::string& key_path,
                       const std::string& text) {
  expect_error([&] { load_scenario_text(yaml, "t.yaml"); }, "t.yaml", line, key_path, text);
}

TEST(ScenarioErrors, MessageFormat) {
  const ScenarioError e("a.yaml", 3, 5, "box.mass_kg", "bad");
  EXPECT_STREQ(e.what(), "a.yaml:3:5: box.mass_kg: bad");
  const ScenarioError unknown_line("--set", 0, 0, "box.x", "bad");
  EXPECT_STREQ(unknown_line.what(), "--set: box.x: bad");
}

TEST(ScenarioErrors, UnknownKeySuggestsNearest) {
  // Line 3: `widht_m` is a typo of `width_m`; column 3 is where the key starts.
  expect_text_error(R"(arena:
  name: a
  widht_m: 3
)",
                    3, "arena.widht_m", "did you mean 'width_m'?");
  // Top-level group misspelt.
  expect_text_error("box: {}\nobserverr: {}\n", 2, "observerr", "did you mean 'observer'?");
  // Behaviour keys come from the shared table.
  expect_text_error("behavior:\n  d1d2_treshold_px: 20\n", 2, "behavior.d1d2_treshold_px",
                    "did you mean 'd1d2_threshold_px'?");
  // Nothing close: the known keys are listed.
  expect_text_error("timing:\n  zzzzzzzz: 1\n", 2, "timing.zzzzzzzz", "known keys here");
}

TEST(ScenarioErrors, ColumnPointsAtTheKey) {
  try {
    load_scenario_text("box:\n    lenght_m: 1\n", "t.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 5);
  }
}

TEST(ScenarioErrors, WrongType) {
  // Line 2: a string where a number belongs.
  expect_text_error("box:\n  mass_kg: heavy\n", 2, "box.mass_kg", "expected a number");
  // Line 3: a map where a list belongs.
  expect_text_error("floor:\n  box_mu: 0.3\n  patches: {mu: 1}\n", 3, "floor.patches",
                    "expected a list");
  expect_text_error("experiment:\n  trials: 2.5\n", 2, "experiment.trials",
                    "expected a whole number");
  expect_text_error("arena:\n  walls: maybe\n", 2, "arena.walls", "true or false");
  expect_text_error("box:\n  colour: [1, 2]\n", 2, "box.colour", "[r, g, b]");
  expect_text_error("box:\n  markers: {kind: sphere}\n", 2, "box.markers.kind",
                    "one of patch, cube");
  expect_text_error("experiment:\n  stop:\n    kind: box_touch_goal\n", 3, "experiment.stop.kind",
                    "did you mean 'box_touches_goal'?");
  expect_text_error("arena: 5\n", 1, "arena", "expected a map");
  expect_text_error("- a\n- b\n", 1, "", "must be a map");
  expect_text_error("box:\n  mass_kg: .nan\n", 2, "box.mass_kg", "expected a number");
}

TEST(ScenarioErrors, OutOfRange) {
  expect_text_error("box:\n  length_m: -0.8\n", 2, "box.length_m", "out of range");
  expect_text_error("floor:\n  box_mu: -0.1\n", 2, "floor.box_mu", "out of range");
  expect_text_error("experiment:\n  trials: 0\n", 2, "experiment.trials", "out of range");
  expect_text_error("timing:\n  physics_hz: 0\n", 2, "timing.physics_hz", "out of range");
  expect_text_error("observer:\n  rate_hz: -5\n", 2, "observer.rate_hz", "out of range");
  expect_text_error("box:\n  colour: [0, 300, 0]\n", 2, "box.colour.1", "out of range");
  expect_text_error("observer:\n  red: {h_min: 181}\n", 2, "observer.red.h_min", "out of range");
  // The behaviour table's own bounds.
  expect_text_error("behavior:\n  d1d2_threshold_px: 0\n", 2, "behavior.d1d2_threshold_px",
                    "out of range");
  // A vote that needs more WAITING robots than the scenario has (here none).
  expect_text_error("behavior:\n  push_vote_k: 3\n", 2, "behavior.push_vote_k",
                    "but the scenario has 0: COOPERATIVE PUSH would never start");
  // Cross-field: T_min > T_max, reported at the behavior map.
  expect_text_error("behavior:\n  push_min_s: 7\n  push_max_s: 5\n", 2, "behavior",
                    "push_min_s must not exceed push_max_s");
  // A box outside the (default 3.658 × 3.353 m) arena.
  expect_text_error("box:\n  pose: {x_m: 5, y_m: 1}\n", 2, "box.pose", "outside the arena");
  expect_text_error("experiment:\n  randomise:\n    box_x_m: [2, 1]\n", 3,
                    "experiment.randomise.box_x_m", "min exceeds max");
  // The per-trial floor.
  expect_text_error("experiment:\n  randomise:\n    floor:\n      patches: -1\n", 4,
                    "experiment.randomise.floor.patches", "out of range");
  expect_text_error("experiment:\n  randomise:\n    floor:\n      patch_mu: [0.6, 0.3]\n", 4,
                    "experiment.randomise.floor.patch_mu", "min exceeds max");
  expect_text_error("experiment:\n  randomise:\n    floor:\n      patch_size_m: [0, 0.3]\n", 4,
                    "experiment.randomise.floor.patch_size_m.0", "out of range");
}

TEST(ScenarioErrors, ZeroResolution) {
  expect_text_error("overhead:\n  intrinsics:\n    width_px: 0\n", 3,
                    "overhead.intrinsics.width_px", "out of range");
  expect_text_error("eye:\n  height_px: -144\n", 2, "eye.height_px", "out of range");
}

TEST(ScenarioErrors, FovOutOfRange) {
  expect_text_error("overhead:\n  intrinsics:\n    hfov_deg: 179.5\n", 3,
                    "overhead.intrinsics.hfov_deg", "(1, 179) deg");
  expect_text_error("eye:\n  hfov_deg: 1\n", 2, "eye.hfov_deg", "out of range");
  // Explicit intrinsics whose focal length implies a FOV above 179°.
  expect_text_error(R"(overhead:
  position: {x_m: 1.8, y_m: -2, z_m: 3}
  look_at: {x_m: 1.8, y_m: 1.6, z_m: 0}
  intrinsics: {fx_px: 5, fy_px: 5, cx_px: 960, cy_px: 540}
)",
                    4, "overhead.intrinsics.fx_px", "outside (1°, 179°)");
}

TEST(ScenarioErrors, PartialIntrinsics) {
  expect_text_error("overhead:\n  intrinsics:\n    cx_px: 900\n", 3, "overhead.intrinsics.cx_px",
                    "given without fx_px");
  expect_text_error("overhead:\n  intrinsics:\n    fx_px: 900\n", 3, "overhead.intrinsics.fy_px",
                    "fy_px must be > 0");
}

TEST(ScenarioErrors, CameraSeesNoneOfTheArena) {
  // Line 3: looking away from the arena (towards −y from behind its bottom edge).
  expect_text_error(R"(overhead:
  position: {x_m: 1.8, y_m: -2.0, z_m: 2.9}
  look_at: {x_m: 1.8, y_m: -6.0, z_m: 2.0}
)",
                    3, "overhead.look_at", "faces away");
  // Looking horizontally along the bottom edge: the floor is in front but far below the
  // image's lower border.
  expect_text_error(R"(overhead:
  position: {x_m: 1.8, y_m: -2.0, z_m: 2.9}
  look_at: {x_m: 10.0, y_m: -2.0, z_m: 2.9}
)",
                    3, "overhead.look_at", "sees none of the arena");
  expect_text_error(R"(overhead:
  position: {x_m: 1, y_m: 1, z_m: 1}
  look_at: {x_m: 1, y_m: 1, z_m: 1}
)",
                    3, "overhead.look_at", "must differ");
}

TEST(ScenarioErrors, FoldingDistortion) {
  // Strong barrel distortion: r(1 − 0.6 r²) peaks at r = 0.75 with r_d = 0.5, short of the
  // 70° C920 image's corner radius (0.80): the image folds over. Line 5 holds k1.
  expect_text_error(R"(overhead:
  position: {x_m: -0.8, y_m: -1.8, z_m: 2.9}
  look_at: {x_m: 1.1, y_m: 1.17, z_m: 0}
  intrinsics:
    distortion: {k1: -0.6}
)",
                    5, "overhead.intrinsics.distortion.k1", "folds the image");
  // A negative k3 dominates far out: named as k3.
  expect_text_error(R"(overhead:
  position: {x_m: -0.8, y_m: -1.8, z_m: 2.9}
  look_at: {x_m: 1.1, y_m: 1.17, z_m: 0}
  intrinsics:
    distortion:
      k1: 0.1
      k3: -3
)",
                    7, "overhead.intrinsics.distortion.k3", "folds the image");
}

TEST(ScenarioErrors, MalformedYaml) {
  // Line 2: an unterminated flow map.
  expect_text_error("arena:\n  name: {a: b\n", 3, "", "malformed YAML");
  expect_error([] { load_scenario_text("box: [1, 2\n", "bad.yaml"); }, "bad.yaml", 2, "",
               "malformed YAML");
  // Duplicate keys are an error, not a silent pick.
  expect_text_error("box:\n  mass_kg: 1\n  mass_kg: 2\n", 3, "box.mass_kg", "duplicate key");
}

TEST(ScenarioErrors, MalformedYamlInFileNamesTheFile) {
  TempFiles files;
  files.write("base.yaml", "arena:\n  width_m: [\n");
  const std::string top = files.write("top.yaml", "extends: base.yaml\n");
  expect_error([&] { load_scenario(top); }, files.path("base.yaml"), 3, "", "malformed YAML");
}

TEST(ScenarioErrors, MissingFile) {
  expect_error([] { load_scenario("no/such/file.yaml"); }, "no/such/file.yaml", 0, "",
               "no such scenario file");
}

TEST(ScenarioErrors, MissingExtends) {
  TempFiles files;
  // Line 2 names a file that does not exist.
  const std::string top = files.write("top.yaml", "# an experiment\nextends: arena9.yaml\n");
  expect_error([&] { load_scenario(top); }, top, 2, "extends", "no such file");
}

TEST(ScenarioErrors, ExtendsCycle) {
  TempFiles files;
  files.write("a.yaml", "extends: b.yaml\n");
  files.write("b.yaml", "box: {}\nextends: a.yaml\n");
  // a → b → a: reported in b.yaml, line 2.
  expect_error([&] { load_scenario(files.path("a.yaml")); }, files.path("b.yaml"), 2, "extends",
               "extends cycle");
  files.write("self.yaml", "extends: self.yaml\n");
  expect_error([&] { load_scenario(files.path("self.yaml")); }, files.path("self.yaml"), 1,
               "extends", "extends cycle");
}

TEST(ScenarioErrors, ErrorInBaseFileNamesTheBaseFile) {
  TempFiles files;
  files.write("arena.yaml", "arena:\n  width_m: 3\n  lenth_m: 3\n");
  const std::string top = files.write("exp.yaml", "extends: arena.yaml\nbox: {mass_kg: 1}\n");
  expect_error([&] { load_scenario(top); }, files.path("arena.yaml"), 3, "arena.lenth_m",
               "did you mean 'length_m'?");
}

TEST(ScenarioErrors, BadSet) {
  expect_error([] { parse_override("box.mass_kg"); }, "--set", 0, "", "expected key.path=value");
  expect_error([] { parse_override("box..mass_kg=1"); }, "--set", 0, "box..mass_kg", "empty key");
  expect_error([] { parse_override("=1"); }, "--set", 0, "", "empty key");
  // An unknown key set from the command line: the error says --set.
  expect_error([] { load_scenario_text("", "t.yaml", {parse_override("box.mass=1")}); }, "--set", 0,
               "box.mass", "did you mean 'mass_kg'?");
  // A wrong value from the command line.
  expect_error([] { load_scenario_text("", "t.yaml", {parse_override("box.mass_kg=-1")}); },
               "--set", 0, "box.mass_kg", "out of range");
  expect_error([] { load_scenario_text("", "t.yaml", {parse_override("box.mass_kg=[1")}); },
               "--set", 0, "box.mass_kg", "not valid YAML");
  // List index past the end.
  expect_error(
      [] {
        load_scenario_text("robots: [{id: 0}]\n", "t.yaml", {parse_override("robots.3.id=1")});
      },
      "--set", 0, "robots.3", "no such list entry");
  expect_error([] { load_scenario_text("", "t.yaml", {parse_override("robots.0.id=1")}); }, "--set",
               0, "robots.0", "the list has 0 entries");
  // Descending into a plain value.
  expect_error(
      [] {
        load_scenario_text("box: {mass_kg: 1}\n", "t.yaml", {parse_override("box.mass_kg.x=1")});
      },
      "--set", 0, "box.mass_kg.x", "plain value");
}

TEST(ScenarioErrors, DeepNestingIsRejected) {
  const std::string deep = "box: " + std::string(100, '[') + std::string(100, ']') + "\n";
  expect_text_error(deep, 1, "*", "nesting deeper than");
  // Hundreds of kilobytes of brackets are refused before yaml-cpp spends seconds on them.
  expect_text_error(std::string(200000, '['), 1, "", "nesting deeper than");
  expect_text_error("a:\n  b: " + std::string(100000, '{'), 2, "", "nesting deeper than");
  // Block nesting: compact "- - - ..." lists (yaml-cpp itself gives up first: any error will do).
  std::string dashes;
  for (int i = 0; i < 20000; ++i) dashes += "- ";
  expect_text_error(dashes + "x\n", 1, "*", "");
  expect_text_error(
      "- - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - "
      "- - - - - - - - - - - - - - - - - - - - - - - - - - - - - - x\n",
      1, "*", "nesting deeper than");
  // Brackets inside quotes and comments do not count.
  EXPECT_NO_THROW(load_scenario_text(
      "arena:\n  name: \"" + std::string(100, '[') + "\" # " + std::string(100, '{') + "\n",
      "t.yaml"));
}

TEST(ScenarioErrors, OversizedInputIsRejected) {
  expect_text_error(std::string(300 * 1024, ' '), 0, "", "larger than");
}

TEST(ScenarioErrors, AliasBombIsRejected) {
  // Nine levels of ten aliases each expand to 10⁹ values.
  std::string yaml = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string p = "*a" + std::to_string(i - 1);
    yaml += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + p;
    for (int k = 0; k < 9; ++k) yaml += ", " + p;
    yaml += "]\n";
  }
  try {
    load_scenario_text(yaml, "bomb.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("document too large"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coop::sim
