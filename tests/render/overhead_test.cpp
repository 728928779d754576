// Overhead frames: calibration checkerboards, noise determinism, distractors, the options.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include <opencv2/calib3d.hpp>

#include "render_fixture.hpp"

namespace coop::sim::render::test {
namespace {

// The true inner corners of a board, world frame.
std::vector<cv::Point3d> inner_corners(const Checkerboard& b) {
  std::vector<cv::Point3d> out;
  const double c = std::cos(b.pose.theta), s = std::sin(b.pose.theta);
  for (int j = 1; j < b.squares_y; ++j) {
    for (int i = 1; i < b.squares_x; ++i) {
      const double x = (i - 0.5 * b.squares_x) * b.square_m;
      const double y = (j - 0.5 * b.squares_y) * b.square_m;
      out.emplace_back(b.pose.x + c * x - s * y, b.pose.y + s * x + c * y, 0.0);
    }
  }
  return out;
}

TEST(Checkerboard, FoundWhereTheCameraModelPutsIt) {
  Scenario sc = arena1();  // the lab lens and sensor noise, as in use
  SceneRenderer r(context(), sc);
  Checkerboard board;
  board.pose = Pose2{1.6, 1.4, deg(20)};
  r.add_checkerboard(board);
  WorldSnapshot s = snapshot_of(sc);
  s.robots.clear();
  const cv::Mat frame = r.render_overhead(s);
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> found;
  const cv::Size pattern(board.squares_x - 1, board.squares_y - 1);
  ASSERT_TRUE(cv::findChessboardCorners(
      grey, pattern, found,
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK));
  cv::cornerSubPix(grey, found, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
  std::vector<cv::Point2d> expected;
  const CameraModel& cam = r.overhead_model();
  cv::projectPoints(inner_corners(board), cam.rvec, cam.tvec, cam.K, cam.dist, expected);
  ASSERT_EQ(found.size(), expected.size());
  double worst = 0.0;
  for (const cv::Point2f& f : found) {
    double best = 1e9;
    for (const cv::Point2d& e : expected) best = std::min(best, cv::norm(cv::Point2d(f) - e));
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, 0.5);
  // Without the board there is nothing to find.
  r.clear_extras();
  cv::cvtColor(r.render_overhead(s), grey, cv::COLOR_BGR2GRAY);
  EXPECT_FALSE(cv::findChessboardCorners(grey, pattern, found, cv::CALIB_CB_FAST_CHECK));
}

TEST(OverheadFrame, SameSeedSameFramesOtherSeedOtherNoise) {
  const Scenario sc = arena1();
  SceneRenderer a(context(), sc, 7), b(context(), sc, 7), c(context(), sc, 8);
  const WorldSnapshot s = snapshot_of(sc);
  for (int k = 0; k < 3; ++k) {
    const cv::Mat fa = a.render_overhead(s), fb = b.render_overhead(s), fc = c.render_overhead(s);
    EXPECT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(fa, fc, cv::NORM_L1), 0.0);
  }
}

TEST(OverheadFrame, NoiseHasTheConfiguredSpread) {
  Scenario sc = arena1();
  sc.overhead.noise_sd = 3.0;
  SceneRenderer r(context(), sc);
  const WorldSnapshot s = snapshot_of(sc);
  OverheadOptions clean;
  clean.noise = false;
  cv::Mat noisy, quiet, diff;
  r.render_overhead(s).convertTo(noisy, CV_32F);
  r.render_overhead(s, clean).convertTo(quiet, CV_32F);
  cv::Scalar mean, sd;
  diff = noisy - quiet;
  cv::meanStdDev(diff.reshape(1), mean, sd);
  EXPECT_NEAR(mean[0], 0.0, 0.2);
  EXPECT_NEAR(sd[0], 3.0, 0.3);
}

// The noise is the field of one fill of normals (seeded by the renderer's seed), rounded, at a
// window offset drawn per frame, added with saturation: stored as signed bytes when it fits,
// as its positive and negative parts when it does not (noise_sd 90 reaches past ±128).
void expect_noise_from_the_field(double sd) {
  Scenario sc = arena1();
  sc.overhead.noise_sd = sd;
  const std::uint64_t seed = 17;
  SceneRenderer r(context(), sc, seed);
  const WorldSnapshot s = snapshot_of(sc);
  OverheadOptions clean_options;
  clean_options.noise = false;
  const cv::Mat clean = r.render_overhead(s, clean_options);
  cv::Mat field(clean.rows + 64, clean.cols + 64, CV_32FC3);
  cv::RNG(seed ^ 0x9E3779B97F4A7C15ULL).fill(field, cv::RNG::NORMAL, 0.0, sd);
  cv::Mat plus, minus, negated = -field;
  field.convertTo(plus, CV_8UC3);
  negated.convertTo(minus, CV_8UC3);
  std::mt19937_64 windows(seed);
  std::uniform_int_distribution<int> offset(0, 64);
  for (int frame = 0; frame < 3; ++frame) {
    const int x = offset(windows);
    const int y = offset(windows);
    const cv::Rect w(x, y, clean.cols, clean.rows);
    cv::Mat expected;
    cv::add(clean, plus(w), expected);
    cv::subtract(expected, minus(w), expected);
    EXPECT_EQ(cv::norm(r.render_overhead(s), expected, cv::NORM_INF), 0.0)
        << "noise_sd " << sd << " frame " << frame;
  }
}

TEST(OverheadFrame, NoiseIsTheSeededFieldAtEachFramesWindow) {
  expect_noise_from_the_field(2.0);
  expect_noise_from_the_field(90.0);
}

TEST(OverheadFrame, OptionsDropMovingObjects) {
  const Scenario sc = arena1();
  SceneRenderer r(context(), sc);
  const WorldSnapshot s = snapshot_of(sc);
  OverheadOptions opt;
  opt.noise = false;
  const cv::Mat full = r.render_overhead(s, opt);
  opt.draw_box = false;
  opt.draw_robots = false;
  const cv::Mat empty = r.render_overhead(s, opt);
  EXPECT_GT(cv::countNonZero(hsv_mask(full, 170, 10, 120, 70)), 500);
  EXPECT_EQ(cv::countNonZero(hsv_mask(empty, 170, 10, 120, 70)), 0);
  // The goal stays.
  EXPECT_GT(cv::countNonZero(hsv_mask(empty, 45, 85, 120, 70)), 500);
}

TEST(OverheadFrame, RedDistractorOnTheFloorIsRed) {
  const Scenario sc = arena1();
  SceneRenderer r(context(), sc);
  WorldSnapshot s = snapshot_of(sc);
  OverheadOptions opt;
  opt.noise = false;
  opt.draw_box = false;
  const int before = cv::countNonZero(hsv_mask(r.render_overhead(s, opt), 170, 10, 120, 70));
  FloorPatch patch;
  patch.pose = Pose2{2.8, 2.2, 0.3};
  patch.size_x_m = 0.15;
  patch.size_y_m = 0.10;
  patch.colour = Rgb8{190, 35, 30};
  r.add_floor_patch(patch);
  const cv::Mat frame = r.render_overhead(s, opt);
  const std::vector<Blob> red = blobs(hsv_mask(frame, 170, 10, 120, 70), 20.0);
  ASSERT_EQ(before, 0);
  ASSERT_EQ(red.size(), 1u);
  EXPECT_LT(cv::norm(red[0].centre - r.overhead_model().project(Vec3{2.8, 2.2, 0.0})), 1.0);
}

TEST(OverheadFrame, RgbaReadbackIsThePinholeView) {
  Scenario sc = arena1();
  sc.overhead.intrinsics.distortion = Distortion{};
  SceneRenderer r(context(), sc);
  const cv::Mat& rgba = r.render_overhead_rgba(snapshot_of(sc));
  EXPECT_EQ(rgba.type(), CV_8UC4);
  EXPECT_EQ(rgba.size(), cv::Size(1920, 1080));
  OverheadOptions opt;
  opt.noise = false;
  cv::Mat bgr = r.render_overhead(snapshot_of(sc), opt), converted;
  cv::cvtColor(r.render_overhead_rgba(snapshot_of(sc)), converted, cv::COLOR_RGBA2BGR);
  EXPECT_EQ(cv::norm(bgr, converted, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace coop::sim::render::test
