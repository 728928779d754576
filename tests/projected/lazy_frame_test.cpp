// The pixel loop's lazy frame: the detector reading only the pixels it needs, with the noise
// added there and the half-resolution classes converted only where a noise draw could reach a
// class, finds exactly what it finds in the whole noisy frame, frame after frame (the same
// draws of the noise), as the box and robots move.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "coop/observer/detector.hpp"
#include "coop/sim/render/scene_renderer.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "coop/sim/world.hpp"
#include "coop/trial/lazy_source.hpp"
#include "coop/trial/trial_metrics.hpp"

namespace coop::sim {
namespace {

render::RenderContext& context() {
  static render::RenderContext ctx;
  return ctx;
}

void expect_same(const observer::Blob& a, const observer::Blob& b) {
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.centroid_px.x, b.centroid_px.x);
  EXPECT_EQ(a.centroid_px.y, b.centroid_px.y);
  EXPECT_EQ(a.area_px, b.area_px);
  EXPECT_EQ(a.bbox, b.bbox);
}

void check(const char* file, const std::vector<Override>& overrides) {
  const Scenario sc = load_scenario(file, overrides);
  render::SceneRenderer whole(context(), sc, 5), lazy(context(), sc, 5);
  observer::Detector dw(sc.observer), dl(sc.observer);
  const auto sizes = trial::marker_size_map(sc, whole.overhead_model());
  dw.set_marker_sizes(sizes);
  dl.set_marker_sizes(sizes);
  WorldSnapshot s = World(sc, 3).snapshot();
  trial::LazyState state;
  int valid = 0;
  for (int k = 0; k < 12; ++k) {
    // The box drifts and turns (towards end-on, where the markers merge and split).
    s.box.pose.x += 0.05;
    s.box.pose.y += 0.08;
    s.box.pose.theta += 0.14;
    for (RobotSnapshot& r : s.robots) r.pose.y += 0.06;
    const observer::Detections a = dw.detect(whole.render_overhead(s), 1, 0.0);
    trial::LazySource source(lazy.render_overhead_lazy(s), state);
    const observer::Detections b = dl.detect(source, 1, 0.0);
    expect_same(a.marker_a, b.marker_a);
    expect_same(a.marker_b, b.marker_b);
    expect_same(a.goal, b.goal);
    ASSERT_EQ(a.robots.size(), b.robots.size());
    for (std::size_t i = 0; i < a.robots.size(); ++i)
      expect_same(a.robots[i].second, b.robots[i].second);
    EXPECT_EQ(a.split, b.split);
    EXPECT_EQ(a.red_candidates, b.red_candidates);
    valid += a.marker_a.valid + a.marker_b.valid + a.goal.valid;
    // The whole lazy frame is the whole noisy frame, byte for byte.
    if (k == 5) {
      cv::Mat w = whole.render_overhead(s), l;
      lazy.render_overhead_lazy(s).whole(l);
      EXPECT_EQ(cv::norm(w, l, cv::NORM_INF), 0.0);
    }
  }
  EXPECT_GT(valid, 20);  // the frames showed something to detect
}

// The half-resolution class bits the lazy source makes equal the conversion of every sample,
// bit for bit, and each class's extent holds all its bits.
void check_classes(const char* file, const std::vector<Override>& overrides) {
  const Scenario sc = load_scenario(file, overrides);
  render::SceneRenderer renderer(context(), sc, 9);
  const observer::Detector d(sc.observer);
  trial::LazyState state;
  WorldSnapshot s = World(sc, 4).snapshot();
  long set = 0;
  // Kept between frames as the detector keeps them: the source clears only the last extents.
  std::vector<cv::Mat> bits;
  std::vector<cv::Rect> extents;
  for (int k = 0; k < 10; ++k) {
    s.box.pose.x -= 0.04;
    s.box.pose.theta += 0.2;
    for (RobotSnapshot& r : s.robots) r.pose.x += 0.05;
    const render::LazyOverheadFrame& frame = renderer.render_overhead_lazy(s);
    cv::Mat half;
    frame.half(half);
    std::vector<cv::Mat> expected;
    d.classify_bgr(half, expected);
    trial::LazySource source(frame, state);
    ASSERT_TRUE(source.half_classes(d, bits, extents));
    ASSERT_EQ(bits.size(), expected.size());
    for (std::size_t g = 0; g < bits.size(); ++g) {
      EXPECT_EQ(cv::norm(bits[g], expected[g], cv::NORM_INF), 0.0) << file << " frame " << k;
      set += cv::countNonZero(expected[g]);
    }
    for (std::size_t c = 0; c < extents.size(); ++c) {
      cv::Mat outside = expected[c / 8] & cv::Scalar(1 << (c % 8));
      if (!extents[c].empty()) outside(extents[c]).setTo(0);
      EXPECT_EQ(cv::countNonZero(outside), 0) << file << " class " << c;
    }
  }
  EXPECT_GT(set, 1000);  // markers, goal and LEDs were in view
}

TEST(LazyFrame, HalfClassesEqualConvertingEverySample) {
  check_classes("scenarios/exp_a.yaml", {});
  check_classes("scenarios/exp_d.yaml", {});
  // Strong noise: more of the frame may reach a class.
  check_classes("scenarios/exp_b.yaml", {{"overhead.noise_sd", "9"}});
}

TEST(LazyFrame, DetectionsEqualTheWholeFramePass) {
  check("scenarios/exp_a.yaml", {});
  check("scenarios/exp_c.yaml", {});
}

TEST(LazyFrame, WithBlurTheWholeFrameIsUsedAndStillEqual) {
  check("scenarios/exp_b.yaml", {{"overhead.blur_sigma_px", "0.8"}});
}

}  // namespace
}  // namespace coop::sim
