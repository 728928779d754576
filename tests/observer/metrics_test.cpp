// The thesis's metrics (docs/observer.md) against hand-worked cases, in pixels and in metres
// through one code path.
#include <gtest/gtest.h>

#include <cmath>

#include "camera_fixture.hpp"
#include "coop/observer/metrics.hpp"
#include "coop/platform/math.hpp"

namespace coop::observer {
namespace {

constexpr double kDeg = coop::kPi / 180.0;

// A box of half-length `half` centred at c with its marker axis at `angle_deg`.
TraceSample box_at(double t, cv::Point2d c, double angle_deg, cv::Point2d goal,
                   double half = 40.0) {
  TraceSample s;
  s.t_s = t;
  const cv::Point2d u(std::cos(angle_deg * kDeg), std::sin(angle_deg * kDeg));
  s.marker_a = c + half * u;
  s.marker_b = c - half * u;
  s.goal = goal;
  s.a_valid = s.b_valid = s.goal_valid = true;
  return s;
}

MetricsOptions every_sample() {
  return MetricsOptions{0.0, 0.0};
}

TEST(Metrics, StraightPathToTheGoalHasEfficiencyOne) {
  const cv::Point2d goal(500, 100);
  std::vector<TraceSample> trace;
  for (int i = 0; i <= 10; ++i) trace.push_back(box_at(2.0 * i, {100 + 40.0 * i, 100}, 90, goal));
  trace.back().stop = true;  // the box touches the goal
  const TrialMetrics m = compute_metrics(trace, every_sample());
  ASSERT_TRUE(m.ok);
  EXPECT_TRUE(m.reached_goal);
  EXPECT_DOUBLE_EQ(m.d_optimal, 400.0);
  EXPECT_DOUBLE_EQ(m.d_actual, 400.0);
  EXPECT_DOUBLE_EQ(m.path_efficiency, 1.0);
  EXPECT_DOUBLE_EQ(m.completion_time_s, 20.0);
  EXPECT_NEAR(m.angular_displacement_deg, 0.0, 1e-9);
  EXPECT_NEAR(m.cumulative_angular_displacement_deg, 0.0, 1e-9);
  EXPECT_NEAR(m.final_distance, 0.0, 1e-9);
  EXPECT_EQ(m.path.size(), 11u);
}

TEST(Metrics, DetourHasEfficiencyOfTheHandWorkedRatio) {
  // (0,0) → (30,0) → (30,40), goal at (30,40): optimal 50, actual 70.
  const cv::Point2d goal(30, 40);
  std::vector<TraceSample> trace = {box_at(0, {0, 0}, 0, goal), box_at(1, {30, 0}, 0, goal),
                                    box_at(2, {30, 40}, 0, goal)};
  const TrialMetrics m = compute_metrics(trace, every_sample());
  EXPECT_DOUBLE_EQ(m.path_efficiency, 50.0 / 70.0);
  EXPECT_FALSE(m.reached_goal);  // no stop flag, no radius
  EXPECT_DOUBLE_EQ(m.completion_time_s, 2.0);
}

TEST(Metrics, QuarterTurnIsNinetyDegrees) {
  std::vector<TraceSample> trace;
  for (int i = 0; i <= 9; ++i) trace.push_back(box_at(i, {200, 200}, 10.0 * i, {0, 0}));
  const TrialMetrics m = compute_metrics(trace, every_sample());
  EXPECT_NEAR(m.angular_displacement_deg, 90.0, 1e-9);
  EXPECT_NEAR(m.cumulative_angular_displacement_deg, 90.0, 1e-9);
}

TEST(Metrics, WiggleCumulatesEverySwing) {
  // 0 → +10 → −5 → +20 → 0: swings of 10, 15, 25 and 20 degrees; net 0.
  std::vector<TraceSample> trace;
  const double angles[] = {0, 10, -5, 20, 0};
  for (int i = 0; i < 5; ++i)
    trace.push_back(box_at(i, {100.0 + 10 * i, 50}, angles[i], {500, 50}));
  const TrialMetrics m = compute_metrics(trace, every_sample());
  EXPECT_NEAR(m.angular_displacement_deg, 0.0, 1e-9);
  EXPECT_NEAR(m.cumulative_angular_displacement_deg, 70.0, 1e-9);
}

TEST(Metrics, MarkerLabelSwapIsNotAHalfTurn) {
  // The Observer labels markers by image x: as the box turns through vertical, A and B swap.
  std::vector<TraceSample> trace;
  for (int i = 0; i <= 6; ++i) {
    TraceSample s = box_at(i, {300, 300}, 80.0 + 4.0 * i, {0, 0});  // 80° → 104°
    if (s.marker_b.x < s.marker_a.x) std::swap(s.marker_a, s.marker_b);
    trace.push_back(s);
  }
  ASSERT_NEAR(axis_angle_deg(trace.front(), trace.back()), 180.0 - 24.0, 1e-9);  // raw labels
  const TrialMetrics m = compute_metrics(trace, every_sample());
  EXPECT_NEAR(m.angular_displacement_deg, 24.0, 1e-9);
  EXPECT_NEAR(m.cumulative_angular_displacement_deg, 24.0, 1e-9);
}

TEST(Metrics, SamplingIntervalSkipsJitterBetweenTicks) {
  // 10 Hz frames moving 1 px/frame along x with a ±3 px y jitter on off-tick frames.
  std::vector<TraceSample> trace;
  for (int i = 0; i <= 100; ++i) {
    const double jitter = i % 10 == 0 ? 0.0 : (i % 2 ? 3.0 : -3.0);
    trace.push_back(box_at(0.1 * i, {100.0 + i, 200 + jitter}, 90, {200, 200}));
  }
  const TrialMetrics every = compute_metrics(trace, every_sample());
  const TrialMetrics sampled = compute_metrics(trace, MetricsOptions{1.0, 0.0});
  EXPECT_EQ(sampled.path.size(), 11u);
  EXPECT_NEAR(sampled.d_actual, 100.0, 1e-6);
  EXPECT_NEAR(sampled.path_efficiency, 1.0, 1e-9);
  EXPECT_GT(every.d_actual, 150.0);
}

TEST(Metrics, GoalRadiusEndsThePath) {
  std::vector<TraceSample> trace;
  for (int i = 0; i <= 10; ++i) trace.push_back(box_at(i, {100.0 + 50 * i, 0}, 90, {700, 0}));
  const TrialMetrics m = compute_metrics(trace, MetricsOptions{0.0, 160.0});
  EXPECT_TRUE(m.reached_goal);
  EXPECT_DOUBLE_EQ(m.completion_time_s, 9.0);  // centroid at 550: 150 px from the goal
  EXPECT_DOUBLE_EQ(m.d_actual, 450.0);
  EXPECT_DOUBLE_EQ(m.final_distance, 150.0);
  // The optimal path ends where the region begins: a straight push is fully efficient.
  EXPECT_DOUBLE_EQ(m.d_optimal, 600.0 - 150.0);
  EXPECT_DOUBLE_EQ(m.path_efficiency, 1.0);
}

TEST(Metrics, InvalidSamplesAndMissingGoal) {
  std::vector<TraceSample> trace = {box_at(0, {0, 0}, 0, {10, 0}),
                                    box_at(1, {500, 500}, 45, {10, 0}),
                                    box_at(2, {5, 0}, 0, {10, 0})};
  trace[1].b_valid = false;  // a wild frame with one marker: skipped
  for (auto& s : trace) s.goal_valid = false;
  trace[2].goal_valid = true;  // the goal seen only at the end
  const TrialMetrics m = compute_metrics(trace, every_sample());
  EXPECT_DOUBLE_EQ(m.d_actual, 5.0);
  EXPECT_DOUBLE_EQ(m.d_optimal, 10.0);  // the goal as first seen
  EXPECT_DOUBLE_EQ(m.final_distance, 5.0);
  for (auto& s : trace) s.goal_valid = false;
  const TrialMetrics none = compute_metrics(trace, every_sample());
  EXPECT_TRUE(std::isnan(none.d_optimal));
  EXPECT_TRUE(std::isnan(none.final_distance));
  EXPECT_FALSE(compute_metrics({}, every_sample()).ok);
}

TEST(Metrics, SameFunctionsForPixelsAndMetres) {
  std::vector<TraceSample> px, m;
  const double angles[] = {0, 5, 12, 8, 20};
  for (int i = 0; i < 5; ++i) {
    px.push_back(box_at(i, {100.0 + 37 * i, 80.0 + 11 * i * i}, angles[i], {400, 300}, 40));
    m.push_back(box_at(i, {0.1 + 0.037 * i, 0.08 + 0.011 * i * i}, angles[i], {0.4, 0.3}, 0.04));
  }
  const TrialMetrics a = compute_metrics(px, every_sample()),
                     b = compute_metrics(m, every_sample());
  EXPECT_NEAR(a.path_efficiency, b.path_efficiency, 1e-9);
  EXPECT_NEAR(a.angular_displacement_deg, b.angular_displacement_deg, 1e-9);
  EXPECT_NEAR(a.cumulative_angular_displacement_deg, b.cumulative_angular_displacement_deg, 1e-9);
  EXPECT_NEAR(a.final_distance / 1000.0, b.final_distance, 1e-9);
}

TEST(Metrics, ObserverBesideGroundTruthThroughTheFloorMapper) {
  const CameraCalibration cal = testing::look_at_camera({1.83, -0.6, 2.9}, {1.83, 1.5, 0.0});
  const FloorMapper mapper(cal);
  const double top = 0.183, goal_h = 0.15;
  std::vector<TraceSample> truth, px;
  for (int i = 0; i <= 20; ++i) {
    TraceSample t = box_at(i, {1.0 + 0.05 * i, 0.8 + 0.08 * i}, 10.0 + i, {2.2, 2.9}, 0.35);
    t.centroid = (t.marker_a + t.marker_b) * 0.5;
    truth.push_back(t);
    TraceSample p = t;  // what a perfect Observer sees: projections of the 3-D points
    p.marker_a = mapper.floor_to_pixel(cv::Point3d(t.marker_a.x, t.marker_a.y, top));
    p.marker_b = mapper.floor_to_pixel(cv::Point3d(t.marker_b.x, t.marker_b.y, top));
    p.goal = mapper.floor_to_pixel(cv::Point3d(t.goal.x, t.goal.y, goal_h));
    p.centroid.reset();
    if (p.marker_b.x < p.marker_a.x) std::swap(p.marker_a, p.marker_b);
    px.push_back(p);
  }
  const TrialEvaluation e = evaluate_trial(px, truth, &mapper, MetricsOptions{1.0, 0.0},
                                           MetricsOptions{1.0, 0.0}, top, goal_h);
  ASSERT_TRUE(e.observer_px.ok && e.truth.ok && e.observer_floor.ok);
  EXPECT_NEAR(e.observer_final_distance_mm, e.truth_final_distance_mm, 1e-3);
  EXPECT_NEAR(e.observer_floor.path_efficiency, e.truth.path_efficiency, 1e-9);
  EXPECT_NEAR(e.observer_floor.angular_displacement_deg, 20.0, 1e-6);
  EXPECT_NEAR(e.truth.angular_displacement_deg, 20.0, 1e-9);
  // In pixels the perspective distorts angles and lengths: the thesis's figures differ.
  EXPECT_GT(std::abs(e.observer_px.angular_displacement_deg - 20.0), 0.1);
  const TrialEvaluation no_map =
      evaluate_trial(px, truth, nullptr, MetricsOptions{}, MetricsOptions{}, top, goal_h);
  EXPECT_TRUE(std::isnan(no_map.observer_final_distance_mm));
}

TEST(Aggregate, MeanAndSampleSd) {
  const MeanSd r = mean_sd({2, 4, 4, 4, 5, 5, 7, 9, NAN});
  EXPECT_EQ(r.n, 8u);
  EXPECT_DOUBLE_EQ(r.mean, 5.0);
  EXPECT_NEAR(r.sd, std::sqrt(32.0 / 7.0), 1e-12);
  EXPECT_DOUBLE_EQ(mean_sd({3.0}).sd, 0.0);
  EXPECT_TRUE(std::isnan(mean_sd({}).mean));
}

TEST(Aggregate, HistogramOfEightBins) {
  const std::vector<int> h = histogram({0, 10, 49.9, 50, 399, 400, 1000, -5}, 8, 0, 400);
  const std::vector<int> want = {4, 1, 0, 0, 0, 0, 0, 3};
  EXPECT_EQ(h, want);
  EXPECT_THROW(histogram({}, 0, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace coop::observer
