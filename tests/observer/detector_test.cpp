// The colour-blob pipeline on synthetic frames with blobs at known places.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "coop/observer/detector.hpp"
#include "scene.hpp"

namespace coop::observer {
namespace {

using namespace testing;

double dist(const cv::Point2d& a, const cv::Point2d& b) {
  return cv::norm(a - b);
}

// A box seen from above: two rotated red squares, the goal, two robots' LEDs.
struct Scene {
  cv::Mat img = blank();
  cv::Point2d a{300.37, 410.81}, b{812.6, 290.25}, goal{1050.5, 120.5}, r1{500.3, 600.7},
      r2{150.2, 100.9};
  Scene() {
    fill_square(img, a, 24.0, 0.3, kRed);
    fill_square(img, b, 21.5, 0.3, kRed);
    cv::rectangle(img, cv::Point(1030, 101), cv::Point(1071, 140), kGreen, cv::FILLED);
    fill_disc(img, r1, 9.0, kBlue);
    fill_disc(img, r2, 8.0, kYellow);
  }
};

TEST(Detector, CentroidsWithinHalfPixelOfTheDrawnShapes) {
  Scene s;
  Detector det(test_config());
  const Detections d = det.detect(s.img, 7, 1.25);
  ASSERT_TRUE(d.marker_a.valid);
  ASSERT_TRUE(d.marker_b.valid);
  ASSERT_TRUE(d.goal.valid);
  EXPECT_LT(dist(d.marker_a.centroid_px, s.a), 0.5);  // A has the smaller x
  EXPECT_LT(dist(d.marker_b.centroid_px, s.b), 0.5);
  EXPECT_LT(dist(d.goal.centroid_px, s.goal), 0.5);
  ASSERT_EQ(d.robots.size(), 2u);
  EXPECT_EQ(d.robots[0].first, 1);
  EXPECT_TRUE(d.robots[0].second.valid);
  EXPECT_LT(dist(d.robots[0].second.centroid_px, s.r1), 0.5);
  EXPECT_EQ(d.robots[1].first, 2);
  EXPECT_LT(dist(d.robots[1].second.centroid_px, s.r2), 0.5);
  EXPECT_NEAR(d.marker_a.area_px, 24.0 * 24.0, 24.0 * 4);  // contour area ≈ drawn area
  EXPECT_TRUE(d.marker_a.bbox.contains(cv::Point(cvRound(s.a.x), cvRound(s.a.y))));

  const ObserverPoints p = d.points();
  EXPECT_EQ(p.seq, 7u);
  EXPECT_DOUBLE_EQ(p.stamp_s, 1.25);
  EXPECT_DOUBLE_EQ(p.marker_a.x_px, d.marker_a.centroid_px.x);
  EXPECT_DOUBLE_EQ(p.goal.y_px, d.goal.centroid_px.y);
  ASSERT_EQ(p.robots.size(), 2u);
  EXPECT_EQ(p.robots[1].robot_id, 2);
  EXPECT_TRUE(p.robots[1].point.valid);
}

TEST(Detector, CentroidsStayWithinHalfPixelUnderSensorNoise) {
  Scene s;
  cv::Mat noise(s.img.size(), CV_16SC3);
  cv::RNG rng(42);
  rng.fill(noise, cv::RNG::NORMAL, 0, 4.0);
  cv::Mat noisy;
  s.img.convertTo(noisy, CV_16SC3);
  noisy += noise;
  noisy.convertTo(noisy, CV_8UC3);
  Detector det(test_config());
  const Detections d = det.detect(noisy);
  ASSERT_TRUE(d.marker_a.valid && d.marker_b.valid && d.goal.valid);
  EXPECT_LT(dist(d.marker_a.centroid_px, s.a), 0.5);
  EXPECT_LT(dist(d.marker_b.centroid_px, s.b), 0.5);
  EXPECT_EQ(d.red_candidates, 2);
}

TEST(Detector, CentroidMatchesThePixelSetOfAnOddShape) {
  cv::Mat img = blank(640, 480);
  std::vector<cv::Point> l = {{100, 100}, {160, 100}, {160, 120},
                              {120, 120}, {120, 180}, {100, 180}};
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{l}, kRed, cv::LINE_8);
  fill_square(img, {400.5, 300.5}, 20, 0, kRed);
  const cv::Point2d truth_l = [&] {
    cv::Mat only = blank(640, 480);
    cv::fillPoly(only, std::vector<std::vector<cv::Point>>{l}, kRed, cv::LINE_8);
    return pixel_centroid(only, kRed);
  }();
  Detector det(test_config());
  const Detections d = det.detect(img);
  ASSERT_TRUE(d.marker_a.valid);
  EXPECT_LT(dist(d.marker_a.centroid_px, truth_l), 0.5);
}

TEST(Detector, RedHueWrapsAroundZero) {
  cv::Mat img = blank(640, 480);
  fill_square(img, {100, 100}, 20, 0, kRed);      // hue just above 0
  fill_square(img, {400, 300}, 20, 0, kDeepRed);  // hue just below 180
  observer::ObserverConfig wrap = test_config();
  ASSERT_GT(wrap.red.h_min, wrap.red.h_max);
  Detector det(wrap);
  Detections d = det.detect(img);
  EXPECT_TRUE(d.marker_a.valid);
  EXPECT_TRUE(d.marker_b.valid);
  EXPECT_EQ(d.red_candidates, 2);

  observer::ObserverConfig low_only = wrap;
  low_only.red.h_min = 0;  // [0, 10] no longer wraps: the deep red is gone
  Detector det2(low_only);
  d = det2.detect(img);
  EXPECT_EQ(d.red_candidates, 1);
  EXPECT_LT(dist(d.marker_a.centroid_px, {100, 100}), 0.5);
  EXPECT_FALSE(d.marker_b.valid);
}

TEST(Detector, MissingGoalIsInvalidNotStale) {
  Scene s;
  Detector det(test_config());
  Detections d = det.detect(s.img, 1);
  ASSERT_TRUE(d.goal.valid);
  cv::rectangle(s.img, cv::Point(1020, 90), cv::Point(1080, 150), kFloor, cv::FILLED);
  d = det.detect(s.img, 2);
  EXPECT_FALSE(d.goal.valid);
  const ObserverPoints p = d.points();
  EXPECT_FALSE(p.goal.valid);
  EXPECT_EQ(p.goal.x_px, 0.0);  // no copy of the previous frame's value
  EXPECT_TRUE(p.marker_a.valid);
}

TEST(Detector, EmptyFrameHasNothingValid) {
  Detector det(test_config());
  const Detections d = det.detect(blank(320, 240));
  EXPECT_FALSE(d.marker_a.valid);
  EXPECT_FALSE(d.marker_b.valid);
  EXPECT_FALSE(d.goal.valid);
  for (const auto& r : d.robots) EXPECT_FALSE(r.second.valid);
}

TEST(Detector, SmallRedClutterIsIgnored) {
  Scene s;
  cv::RNG rng(3);
  for (int i = 0; i < 40; ++i) {  // specks of 7×7 px (49 px², above the minimum area)
    const cv::Point c(rng.uniform(20, 1260), rng.uniform(200, 700));
    if (cv::norm(cv::Point2d(c) - s.a) < 60 || cv::norm(cv::Point2d(c) - s.b) < 60) continue;
    cv::rectangle(s.img, c - cv::Point(3, 3), c + cv::Point(3, 3), kRed, cv::FILLED);
  }
  for (int i = 0; i < 100; ++i) {  // single-pixel noise
    s.img.at<cv::Vec3b>(rng.uniform(0, 720), rng.uniform(0, 1280)) = cv::Vec3b(20, 30, 200);
  }
  Detector det(test_config());
  const Detections d = det.detect(s.img);
  EXPECT_GT(d.red_candidates, 2);
  EXPECT_LT(dist(d.marker_a.centroid_px, s.a), 0.5);
  EXPECT_LT(dist(d.marker_b.centroid_px, s.b), 0.5);
}

TEST(Detector, SpecksBelowTheMinimumAreaAreNotMarkers) {
  cv::Mat img = blank(640, 480);
  cv::rectangle(img, cv::Point(100, 100), cv::Point(103, 103), kRed, cv::FILLED);  // 16 px
  Detector det(test_config());
  const Detections d = det.detect(img);
  EXPECT_EQ(d.red_candidates, 0);
  EXPECT_FALSE(d.marker_a.valid);
}

TEST(Detector, RobotCoveringHalfAMarkerGivesASensiblePoint) {
  Scene s;
  const double side = 24.0;
  // A robot body (dark disc, larger than the marker) over the marker's right half.
  fill_disc(s.img, s.a + cv::Point2d(side / 2 + 20.0, 0.0), 20.0 + 1.0, kDark);
  Detector det(test_config());
  const Detections d = det.detect(s.img);
  ASSERT_TRUE(d.marker_a.valid);
  // Within the marker's own footprint, and the other marker is untouched.
  EXPECT_LT(dist(d.marker_a.centroid_px, s.a), side / 2);
  EXPECT_LT(dist(d.marker_b.centroid_px, s.b), 0.5);
}

TEST(Detector, RobotSplittingAMarkerInTwoStillGivesOneMarker) {
  Scene s;
  // A thin robot-coloured stripe across the middle of marker A cuts it into two halves; the
  // halves must not become "the two markers" (B is smaller than either half would be: no).
  cv::rectangle(s.img, cv::Point(cvRound(s.a.x) - 3, 350), cv::Point(cvRound(s.a.x) + 3, 470),
                kDark, cv::FILLED);
  Detector det(test_config());
  const Detections d = det.detect(s.img);
  ASSERT_TRUE(d.marker_a.valid && d.marker_b.valid);
  EXPECT_EQ(d.red_candidates, 2);
  EXPECT_LT(dist(d.marker_a.centroid_px, s.a), 2.0);  // the halves are symmetric about the cut
  EXPECT_LT(dist(d.marker_b.centroid_px, s.b), 0.5);
}

TEST(Detector, OneMarkerSeenIsAWithBInvalid) {
  cv::Mat img = blank(640, 480);
  fill_square(img, {500.25, 80.5}, 20, 0.1, kRed);
  Detector det(test_config());
  const Detections d = det.detect(img);
  EXPECT_TRUE(d.marker_a.valid);
  EXPECT_FALSE(d.marker_b.valid);
  EXPECT_LT(dist(d.marker_a.centroid_px, {500.25, 80.5}), 0.5);
}

TEST(Detector, MarkerOrderIsByXThenY) {
  cv::Mat img = blank(640, 480);
  fill_square(img, {300, 400}, 20, 0, kRed);
  fill_square(img, {300, 100}, 30, 0, kRed);  // same x, larger, above
  Detector det(test_config());
  const Detections d = det.detect(img);
  EXPECT_LT(dist(d.marker_a.centroid_px, {300, 100}), 0.5);
  EXPECT_LT(dist(d.marker_b.centroid_px, {300, 400}), 0.5);
}

TEST(Detector, CoarseToFineMatchesFullResolution) {
  Scene s;
  fill_disc(s.img, s.a + cv::Point2d(22.0, 3.0), 15.0, kDark);  // a partly covered marker
  cv::RNG rng(9);
  for (int i = 0; i < 30; ++i)  // clutter of every size, some near the markers
    fill_disc(s.img, {rng.uniform(0.0, 1280.0), rng.uniform(0.0, 720.0)}, rng.uniform(1.0, 6.0),
              kRed);
  DetectorOptions full;
  full.coarse_to_fine = false;
  Detector fine(test_config()), exact(test_config(), full);
  const Detections a = fine.detect(s.img), b = exact.detect(s.img);
  EXPECT_EQ(a.red_candidates, b.red_candidates);
  for (auto [p, q] :
       {std::pair{a.marker_a, b.marker_a}, std::pair{a.marker_b, b.marker_b},
        std::pair{a.goal, b.goal}, std::pair{a.robots[0].second, b.robots[0].second}}) {
    ASSERT_EQ(p.valid, q.valid);
    EXPECT_NEAR(p.centroid_px.x, q.centroid_px.x, 1e-9);
    EXPECT_NEAR(p.centroid_px.y, q.centroid_px.y, 1e-9);
    EXPECT_DOUBLE_EQ(p.area_px, q.area_px);
    EXPECT_EQ(p.bbox, q.bbox);
  }
}

TEST(Detector, SmallFramesAreProcessedAtFullResolution) {
  cv::Mat img = blank(24, 20);
  cv::rectangle(img, cv::Point(3, 3), cv::Point(9, 9), kRed, cv::FILLED);
  Detector det(test_config());
  const Detections d = det.detect(img);
  ASSERT_TRUE(d.marker_a.valid);
  EXPECT_LT(dist(d.marker_a.centroid_px, {6, 6}), 0.5);
}

TEST(Detector, RejectsBadConfigAndBadImages) {
  observer::ObserverConfig c = test_config();
  c.green.s_min = 300;
  EXPECT_THROW(Detector{c}, std::invalid_argument);
  c = test_config();
  c.red.h_max = 200;
  EXPECT_THROW(Detector{c}, std::invalid_argument);
  Detector det(test_config());
  EXPECT_THROW(det.detect(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(det.detect(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
}

TEST(Detector, OverlayDrawsOnACopy) {
  Scene s;
  Detector det(test_config());
  const Detections d = det.detect(s.img);
  const cv::Mat before = s.img.clone();
  const cv::Mat over = draw_overlay(s.img, d);
  ASSERT_EQ(over.size(), s.img.size());
  EXPECT_EQ(cv::norm(before, s.img, cv::NORM_INF), 0.0);  // input untouched
  // The D1 line passes halfway between the goal and marker A.
  const cv::Point mid((s.goal + s.a) / 2.0);
  EXPECT_EQ(over.at<cv::Vec3b>(mid), cv::Vec3b(255, 255, 255));
  EXPECT_NE(cv::norm(over, s.img, cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace coop::observer
