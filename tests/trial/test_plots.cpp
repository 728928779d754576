// The figures from the small fixed data folder tests/trial/plot_data (three trials of a made-up
// scenario exp_x, trial 2 timed out; a sweep of one numeric key over two seed sets), drawn by
// tools/plots/coop_plots.py: sizes, axis labels and legend entries are read back from the files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <opencv2/imgcodecs.hpp>

#include "coop/trial/plots.hpp"

namespace coop::trial {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The fixture copied into a fresh folder (the test writes only there), drawn once for all tests.
class FixedFolder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("coop_test_plots_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "plots");
    fs::copy("tests/trial/plot_data", dir_ / "plots" / "data");
    std::vector<std::string> figures;
    for (const char* f : {"exp_x_box_paths", "exp_x_robot_paths", "exp_x_final_distance_hist",
                          "sweep_completion_time_s"})
      figures.push_back((dir_ / "plots" / f).string());
    pngs_ = draw_plots(require_plot_tool(), {(dir_ / "plots").string()}, figures);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string svg(const std::string& stem) {
    return read_text(dir_ / "plots" / (stem + ".svg"));
  }
  static inline fs::path dir_;
  static inline std::vector<std::string> pngs_;
};

TEST_F(FixedFolder, EveryFigureIsAPngOfTheDocumentedSizeAndAnSvg) {
  ASSERT_EQ(pngs_.size(), 4u);
  for (const std::string& png : pngs_) {
    const cv::Mat img = cv::imread(png);
    ASSERT_FALSE(img.empty()) << png;
    EXPECT_EQ(img.cols, kFigureWidthPx) << png;
    EXPECT_EQ(img.rows, kFigureHeightPx) << png;
    EXPECT_NE(read_text(fs::path(png).replace_extension(".svg")).find("<svg"), std::string::npos);
  }
}

TEST_F(FixedFolder, PathFiguresHaveAxisLabelsSceneAndOneLegendEntryPerTrial) {
  for (const char* stem : {"exp_x_box_paths", "exp_x_robot_paths"}) {
    const std::string s = svg(stem);
    EXPECT_EQ(count(s, ">x (m)<"), 1u) << stem;
    EXPECT_EQ(count(s, ">y (m)<"), 1u) << stem;
    EXPECT_EQ(count(s, "trial 0 (success)"), 1u) << stem;
    EXPECT_EQ(count(s, "trial 1 (success)"), 1u) << stem;
    EXPECT_EQ(count(s, "trial 2 (timeout)"), 1u) << stem;
    for (const char* key : {">arena<", ">box at start<", ">goal<"})
      EXPECT_EQ(count(s, key), 1u) << stem << ": " << key;
  }
  const std::string robots = svg("exp_x_robot_paths");
  EXPECT_EQ(count(robots, ">robot 0<"), 1u);
  EXPECT_EQ(count(robots, ">robot 1<"), 1u);
}

TEST_F(FixedFolder, HistogramHasEightBinsAndStatesTheirWidth) {
  const std::string s = svg("exp_x_final_distance_hist");
  EXPECT_EQ(count(s, ">final distance from goal (mm)<"), 1u);
  EXPECT_EQ(count(s, ">trials (count)<"), 1u);
  // Two successful trials, 41.5 and 77.0 mm: (77.0 - 41.5) / 8 = 4.4375 mm; the timeout is left
  // out.
  EXPECT_NE(s.find("8 bins, bin width 4.44 mm"), std::string::npos);
  EXPECT_NE(s.find("successful trials (n = 2)"), std::string::npos);
}

TEST_F(FixedFolder, SweepOfANumericKeyHasANumericAxis) {
  const std::string s = svg("sweep_completion_time_s");
  EXPECT_EQ(count(s, ">robot.speed_m_s<"), 1u);
  EXPECT_EQ(count(s, ">completion time (s)<"), 1u);
  EXPECT_EQ(count(s, ">scenario seed<"), 1u);
  EXPECT_EQ(count(s, ">seed 9001<"), 1u);
  // Points at 0.1, 0.2 and 0.4: a numeric axis has ticks between them, categories would not.
  EXPECT_NE(s.find(">0.15<"), std::string::npos);
  EXPECT_NE(s.find(">0.30<"), std::string::npos);
}

// An interpreter that cannot import matplotlib: Debian's python without its site packages.
class WithoutMatplotlib : public ::testing::Test {
 protected:
  void SetUp() override {
    real_ = require_plot_tool();
    const PlotTool& real = real_;
    dir_ = fs::temp_directory_path() / ("coop_test_plots_missing_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    wrapper_ = dir_ / "python-without-site";
    std::ofstream(wrapper_) << "#!/bin/sh\nexec " << real.python << " -S \"$@\"\n";
    fs::permissions(wrapper_, fs::perms::owner_all);
    setenv("COOP_PYTHON", wrapper_.c_str(), 1);
  }
  void TearDown() override {
    unsetenv("COOP_PYTHON");
    fs::remove_all(dir_);
  }
  PlotTool real_;
  fs::path dir_, wrapper_;
};

TEST_F(WithoutMatplotlib, TheCheckFailsNamingThePackage) {
  try {
    require_plot_tool();
    FAIL() << "no error without matplotlib";
  } catch (const PlotToolError& e) {
    EXPECT_NE(std::string(e.what()).find("python3-matplotlib"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(wrapper_.string()), std::string::npos) << e.what();
  }
}

TEST_F(WithoutMatplotlib, DrawingFailsNamingThePackage) {
  PlotTool tool;
  tool.python = wrapper_.string();
  tool.script = real_.script;
  fs::create_directories(dir_ / "plots");
  fs::copy("tests/trial/plot_data", dir_ / "plots" / "data");
  try {
    draw_plots(tool, {(dir_ / "plots").string()}, {(dir_ / "plots" / "exp_x_box_paths").string()});
    FAIL() << "no error without matplotlib";
  } catch (const PlotToolError& e) {
    EXPECT_NE(std::string(e.what()).find("python3-matplotlib"), std::string::npos) << e.what();
  }
}

TEST(PlotTool, AMissingScriptIsNamedWithWhereItLooked) {
  setenv("COOP_PLOT_SCRIPT", "/nonexistent/coop_plots.py", 1);
  try {
    require_plot_tool();
    ADD_FAILURE() << "no error without the script";
  } catch (const PlotToolError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/coop_plots.py"), std::string::npos);
  }
  unsetenv("COOP_PLOT_SCRIPT");
}

}  // namespace
}  // namespace coop::trial
