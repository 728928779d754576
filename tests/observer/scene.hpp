// Synthetic Observer frames with blobs at known places (no anti-aliasing, so the drawn pixel set
// is exact and its centroid is known analytically or by symmetry).
#pragma once

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "coop/observer/config.hpp"
#include "coop/platform/math.hpp"

namespace coop::observer::testing {

inline const cv::Scalar kFloor(125, 140, 150);  // BGR, low saturation
inline const cv::Scalar kRed(20, 30, 200);      // hue ≈ 2 (OpenCV scale)
inline const cv::Scalar kDeepRed(60, 10, 200);  // hue ≈ 171: the other side of 0
inline const cv::Scalar kGreen(60, 220, 40);
inline const cv::Scalar kBlue(255, 40, 40);     // robot 1's top LED
inline const cv::Scalar kYellow(30, 230, 230);  // robot 2's top LED
inline const cv::Scalar kDark(40, 40, 40);      // a robot's body

inline observer::ObserverConfig test_config() {
  observer::ObserverConfig c;
  c.robot_colours = {{1, observer::HsvRange{110, 130, 120, 255, 70, 255}},
                     {2, observer::HsvRange{25, 35, 120, 255, 70, 255}}};
  c.min_blob_area_px = 30.0;
  return c;
}

inline cv::Mat blank(int w = 1280, int h = 720) {
  return cv::Mat(h, w, CV_8UC3, kFloor);
}

/// Fills a square of side `side` centred at `c` and rotated by `angle_rad`, vertices with
/// 1/256 px precision; returns the polygon's area-weighted centroid (= its centre).
inline cv::Point2d fill_square(cv::Mat& img, cv::Point2d c, double side, double angle_rad,
                               const cv::Scalar& colour) {
  constexpr int kShift = 8;
  std::vector<cv::Point> pts;
  for (int k = 0; k < 4; ++k) {
    const double a = angle_rad + coop::kPi / 4 + k * coop::kPi / 2;
    const double r = side / std::sqrt(2.0);
    pts.emplace_back(cvRound((c.x + r * std::cos(a)) * (1 << kShift)),
                     cvRound((c.y + r * std::sin(a)) * (1 << kShift)));
  }
  cv::fillConvexPoly(img, pts, colour, cv::LINE_8, kShift);
  return c;
}

/// A filled disc centred at a fractional point (1/256 px), no anti-aliasing.
inline void fill_disc(cv::Mat& img, cv::Point2d c, double r, const cv::Scalar& colour) {
  constexpr int kShift = 8;
  cv::circle(img, cv::Point(cvRound(c.x * 256), cvRound(c.y * 256)), cvRound(r * 256), colour,
             cv::FILLED, cv::LINE_8, kShift);
}

/// The centroid of the pixels equal to `colour` (the exact pixel-set truth).
inline cv::Point2d pixel_centroid(const cv::Mat& img, const cv::Scalar& colour) {
  cv::Mat mask;
  cv::inRange(img, colour, colour, mask);
  const cv::Moments m = cv::moments(mask, true);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

}  // namespace coop::observer::testing
