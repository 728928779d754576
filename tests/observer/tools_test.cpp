// coop-observe and coop-calibrate as a user runs them: generated inputs, exit codes, outputs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "coop/observer/calibration.hpp"
#include "coop/observer/config_io.hpp"
#include "scene.hpp"
#include "temp_dir.hpp"

namespace coop::observer {
namespace {

namespace fs = std::filesystem;
using namespace testing;

int run(const std::string& cmd) {
  const int status = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

using test_support::TempDir;

TEST(CoopObserve, ImageFolderGivesOneCsvRowPerFrame) {
  TempDir dir;
  const fs::path frames = dir.path() / "frames";
  fs::create_directories(frames);
  // Three frames: the box moves right; the goal disappears in the last one.
  for (int i = 0; i < 3; ++i) {
    cv::Mat img = blank(640, 480);
    fill_square(img, {100.0 + 20 * i, 300}, 20, 0, kRed);
    fill_square(img, {300.0 + 20 * i, 300}, 20, 0, kRed);
    if (i < 2) cv::rectangle(img, cv::Point(500, 50), cv::Point(539, 89), kGreen, cv::FILLED);
    ASSERT_TRUE(cv::imwrite((frames / ("f" + std::to_string(i) + ".png")).string(), img));
  }
  const fs::path csv = dir.path() / "out.csv", overlay = dir.path() / "overlay";
  ASSERT_EQ(run(std::string(COOP_OBSERVE_BIN) + " --input " + frames.string() + " --csv " +
                csv.string() + " --fps 5 --overlay-dir " + overlay.string()),
            0);
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0][0], "frame");
  EXPECT_EQ(rows[0][2], "a_x");
  for (int i = 0; i < 3; ++i) {
    const auto& r = rows[static_cast<std::size_t>(i) + 1];
    EXPECT_NEAR(std::stod(r[1]), i / 5.0, 1e-9);        // time from --fps
    EXPECT_NEAR(std::stod(r[2]), 100.0 + 20 * i, 0.5);  // a_x
    EXPECT_EQ(r[4], "1");                               // a_valid
    EXPECT_NEAR(std::stod(r[6]), 300.0 + 20 * i, 0.5);  // b_x
    EXPECT_EQ(r[12], i < 2 ? "1" : "0");                // goal_valid
  }
  EXPECT_TRUE(fs::exists(overlay / "overlay_000002.png"));
}

TEST(CoopObserve, ThresholdsFromAConfigFile) {
  TempDir dir;
  cv::Mat img = blank(320, 240);
  cv::rectangle(img, cv::Point(100, 100), cv::Point(130, 130), kGreen, cv::FILLED);
  ASSERT_TRUE(cv::imwrite((dir.path() / "a.png").string(), img));
  observer::ObserverConfig c;
  c.green = observer::HsvRange{100, 120, 120, 255, 70, 255};  // blue-ish: the green goal is not seen
  c.robot_colours = {{4, observer::HsvRange{45, 85, 120, 255, 70, 255}}};  // "robot 4" is green
  save_observer_config(c, (dir.path() / "obs.yaml").string());
  const fs::path csv = dir.path() / "out.csv";
  ASSERT_EQ(run(std::string(COOP_OBSERVE_BIN) + " --input " + dir.path().string() + " --config " +
                (dir.path() / "obs.yaml").string() + " --csv " + csv.string()),
            0);
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(rows[0].back(), "r4_area");
  EXPECT_EQ(rows[1][12], "0");                                      // goal
  EXPECT_EQ(rows[1][rows[1].size() - 2], "1");                      // r4_valid
  EXPECT_NEAR(std::stod(rows[1][rows[1].size() - 4]), 115.0, 0.5);  // r4_x
}

TEST(CoopObserve, UnreadableInputsFailWithNonZeroExit) {
  const std::string bin = COOP_OBSERVE_BIN;
  EXPECT_EQ(run(bin + " --input /nonexistent/video.avi"), 1);
  EXPECT_EQ(run(bin + " --input /dev/video99"), 1);
  TempDir empty;
  EXPECT_EQ(run(bin + " --input " + empty.path().string()), 1);
  std::ofstream(empty.path() / "broken.png") << "not a png";
  EXPECT_EQ(run(bin + " --input " + empty.path().string()), 1);
  EXPECT_EQ(run(bin + " --input " + empty.path().string() + " --config /nonexistent.yaml"), 1);
  EXPECT_EQ(run(bin), 2);  // usage
  EXPECT_EQ(run(bin + " --input x --bogus"), 2);
}

TEST(ConfigFile, RoundTripAndErrorsNameTheKey) {
  TempDir dir;
  observer::ObserverConfig c;
  c.red = observer::HsvRange{172, 8, 100, 255, 60, 250};
  c.min_blob_area_px = 55;
  c.robot_colours = {{1, observer::HsvRange{110, 130, 120, 255, 70, 255}},
                     {2, observer::HsvRange{20, 30, 100, 255, 70, 255}}};
  const std::string path = (dir.path() / "c.yaml").string();
  save_observer_config(c, path);
  const observer::ObserverConfig back = load_observer_config(path);
  EXPECT_EQ(back.red.h_min, 172);
  EXPECT_EQ(back.red.h_max, 8);
  EXPECT_EQ(back.red.v_max, 250);
  EXPECT_DOUBLE_EQ(back.min_blob_area_px, 55);
  ASSERT_EQ(back.robot_colours.size(), 2u);
  EXPECT_EQ(back.robot_colours[1].first, 2);
  EXPECT_EQ(back.robot_colours[1].second.h_max, 30);

  const std::string bad = (dir.path() / "bad.yaml").string();
  std::ofstream(bad) << "%YAML:1.0\n---\ngreen: [1, 2, 3]\n";
  try {
    load_observer_config(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'green'"), std::string::npos);
  }
}

TEST(CoopCalibrate, RealPhotosToACalibrationFile) {
  const fs::path data = "/usr/share/doc/opencv-doc/examples/data";
  if (!fs::exists(data / "left01.jpg")) GTEST_SKIP() << "opencv-doc is not installed";
  TempDir dir;
  for (int i : {1, 2, 3, 4, 5, 6, 7}) {
    const std::string name = "left0" + std::to_string(i) + ".jpg";
    fs::copy_file(data / name, dir.path() / name);
  }
  const fs::path out = dir.path() / "cal.json";
  ASSERT_EQ(run(std::string(COOP_CALIBRATE_BIN) + " --images " + dir.path().string() +
                " --pattern 9x6 --square 0.025 --out " + out.string() + " --floor-image " +
                (dir.path() / "left01.jpg").string() + " --floor-origin 0.5,0.25"),
            0);
  const CameraCalibration cal = load_calibration(out.string());
  EXPECT_EQ(cal.views, 7);
  EXPECT_LT(cal.rms_px, 1.0);
  EXPECT_TRUE(cal.has_floor);
  EXPECT_LT(cal.floor_rms_px, 1.0);
}

TEST(CoopCalibrate, BadArgumentsAndFolders) {
  const std::string bin = COOP_CALIBRATE_BIN;
  TempDir dir;
  const std::string images = " --images " + dir.path().string();
  const std::string out = " --out " + (dir / "x.yaml").string();
  EXPECT_EQ(run(bin + " --images /nonexistent --pattern 9x6 --square 0.025" + out), 1);
  EXPECT_EQ(run(bin + images + " --pattern 9by6 --square 0.025" + out), 2);
  EXPECT_EQ(run(bin + images + " --pattern 9x6 --square -1" + out), 2);
  EXPECT_EQ(run(bin + images + " --pattern 9x6 --square 0.02" + out + " --floor-image a.png"), 2);
  EXPECT_FALSE(fs::exists(dir / "x.yaml"));  // nothing written on a usage error
  for (int i = 0; i < 3; ++i)
    cv::imwrite((dir.path() / ("b" + std::to_string(i) + ".png")).string(), blank(320, 240));
  EXPECT_EQ(
      run(bin + images + " --pattern 9x6 --square 0.025 --out " + (dir.path() / "c.yaml").string()),
      1);  // no board anywhere: fewer than 3 views
}

}  // namespace
}  // namespace coop::observer
