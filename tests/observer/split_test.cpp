// Two box markers that touch or overlap in the image (the box end-on to the camera, or a turned
// box far away) are one red blob: the Observer splits it in two with the known size of one marker,
// and keeps A and B on the same ends from frame to frame.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "coop/observer/detector.hpp"
#include "scene.hpp"

namespace coop::observer {
namespace {

using namespace testing;

// One marker of `side` pixels looks the same size everywhere in these frames.
MarkerSizeMap uniform_sizes(double side, cv::Size image = {1280, 720}) {
  const int cell = 32;
  cv::Mat areas((image.height + cell - 1) / cell, (image.width + cell - 1) / cell, CV_32F,
                cv::Scalar(side * side));
  return MarkerSizeMap(areas, cell);
}

struct Pair {
  cv::Point2d a, b;
};

// Two red squares of `side` px, centres `gap_px` apart along `angle_rad` around (640, 360).
Pair draw_pair(cv::Mat& img, double side, double gap_px, double angle_rad) {
  const cv::Point2d c(640.3, 360.6), u(std::cos(angle_rad), std::sin(angle_rad));
  const Pair p{c - 0.5 * gap_px * u, c + 0.5 * gap_px * u};
  fill_square(img, p.a, side, angle_rad, kRed);
  fill_square(img, p.b, side, angle_rad, kRed);
  return p;
}

double worst_error(const Detections& d, const Pair& truth) {
  const double keep = std::max(cv::norm(d.marker_a.centroid_px - truth.a),
                               cv::norm(d.marker_b.centroid_px - truth.b));
  const double swap = std::max(cv::norm(d.marker_a.centroid_px - truth.b),
                               cv::norm(d.marker_b.centroid_px - truth.a));
  return std::min(keep, swap);
}

TEST(MarkerSplit, WithoutSizesTwoTouchingMarkersAreOneBlob) {
  cv::Mat img = blank();
  draw_pair(img, 30.0, 30.0, 0.4);
  Detector det(test_config());
  const Detections d = det.detect(img);
  EXPECT_EQ(d.red_candidates, 1);
  EXPECT_TRUE(d.marker_a.valid);
  EXPECT_FALSE(d.marker_b.valid);
  EXPECT_FALSE(d.split);
}

TEST(MarkerSplit, TouchingAndOverlappingMarkersResolveWithinTwoPixels) {
  // Apart by 4 px, touching, and overlapping by a third and by half; at any angle.
  for (double gap : {34.0, 30.0, 20.0, 15.0}) {
    for (double angle : {0.0, 0.4, 1.1, 1.57, 2.6}) {
      cv::Mat img = blank();
      const Pair truth = draw_pair(img, 30.0, gap, angle);
      Detector det(test_config());
      det.set_marker_sizes(uniform_sizes(30.0));
      const Detections d = det.detect(img);
      SCOPED_TRACE("gap " + std::to_string(gap) + " px, angle " + std::to_string(angle));
      ASSERT_TRUE(d.marker_a.valid);
      ASSERT_TRUE(d.marker_b.valid);
      EXPECT_TRUE(d.split);
      EXPECT_LT(worst_error(d, truth), 2.0);
    }
  }
}

TEST(MarkerSplit, OneMarkerAloneIsNeverSplit) {
  cv::Mat img = blank();
  fill_square(img, {400.5, 300.5}, 30.0, 0.7, kRed);  // turned 40°: its silhouette is widest
  Detector det(test_config());
  det.set_marker_sizes(uniform_sizes(30.0));
  const Detections d = det.detect(img);
  EXPECT_FALSE(d.split);
  EXPECT_TRUE(d.marker_a.valid);
  EXPECT_FALSE(d.marker_b.valid);
}

TEST(MarkerSplit, SplitBlobHelperPlacesHalvesOnThePrincipalAxis) {
  // A 60 × 30 bar is two 30 px squares side by side: centres 15 px either side of the middle.
  cv::Mat mask(40, 70, CV_8U, cv::Scalar(0));
  cv::rectangle(mask, cv::Rect(5, 5, 60, 30), cv::Scalar(1), cv::FILLED);
  Blob blob{true, {135.0, 220.0}, 1800.0, cv::Rect(100, 200, 70, 40)};
  const std::array<Blob, 2> halves = split_blob(mask, blob, 900.0);
  ASSERT_TRUE(halves[0].valid && halves[1].valid);
  const cv::Point2d left(100 + 5 + 14.5, 200 + 5 + 14.5), right(100 + 5 + 44.5, 200 + 5 + 14.5);
  const bool first_right = halves[0].centroid_px.x > halves[1].centroid_px.x;
  EXPECT_LT(cv::norm(halves[first_right ? 0 : 1].centroid_px - right), 0.6);
  EXPECT_LT(cv::norm(halves[first_right ? 1 : 0].centroid_px - left), 0.6);
}

TEST(MarkerIdentity, LabelsFollowTheMarkersNotTheImageX) {
  // The box turns through vertical in the image: by x the labels would swap.
  Detector det(test_config());
  cv::Point2d first_a;
  for (double angle : {1.2, 1.4, 1.57, 1.75, 1.95}) {
    cv::Mat img = blank();
    const cv::Point2d c(640, 360), u(std::cos(angle), std::sin(angle));
    const cv::Point2d end0 = c - 150.0 * u, end1 = c + 150.0 * u;
    fill_square(img, end0, 24.0, 0.0, kRed);
    fill_square(img, end1, 24.0, 0.0, kRed);
    const Detections d = det.detect(img);
    ASSERT_TRUE(d.marker_a.valid && d.marker_b.valid);
    if (angle == 1.2) first_a = d.marker_a.centroid_px;
    const bool a_is_end0 = cv::norm(d.marker_a.centroid_px - end0) < 1.0;
    const bool first_was_end0 =
        cv::norm(first_a - (c - 150.0 * cv::Point2d(std::cos(1.2), std::sin(1.2)))) < 1.0;
    EXPECT_EQ(a_is_end0, first_was_end0) << "at " << angle << " rad";
  }
}

TEST(MarkerIdentity, AnOccludedMarkerIsInvalidNotStale) {
  Detector det(test_config());
  cv::Mat both = blank();
  fill_square(both, {300.5, 300.5}, 24.0, 0.0, kRed);
  fill_square(both, {700.5, 320.5}, 24.0, 0.0, kRed);
  const Detections d0 = det.detect(both);
  ASSERT_TRUE(d0.marker_a.valid && d0.marker_b.valid);

  cv::Mat one = blank();  // marker B hidden: A stays A, B is invalid, with no old position
  fill_square(one, {305.5, 302.5}, 24.0, 0.0, kRed);
  const Detections d1 = det.detect(one);
  EXPECT_TRUE(d1.marker_a.valid);
  EXPECT_FALSE(d1.marker_b.valid);
  EXPECT_FALSE(d1.points().marker_b.valid);
  EXPECT_EQ(d1.points().marker_b.x_px, 0.0);

  cv::Mat other = blank();  // now only B's end is seen: it is labelled B
  fill_square(other, {695.5, 318.5}, 24.0, 0.0, kRed);
  const Detections d2 = det.detect(other);
  EXPECT_FALSE(d2.marker_a.valid);
  EXPECT_TRUE(d2.marker_b.valid);
}

}  // namespace
}  // namespace coop::observer
