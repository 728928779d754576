// Shared by the render tests: one context per test binary, the two arenas as code (mirroring
// scenarios/arena1.yaml and arena2.yaml), snapshots, and an independent colour-blob finder.
#pragma once

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "coop/platform/math.hpp"
#include "coop/sim/render/scene_renderer.hpp"

namespace coop::sim::render::test {

inline double deg(double d) {
  return d * coop::kPi / 180.0;
}

/// One context per process, as in production.
inline RenderContext& context() {
  static RenderContext ctx;
  return ctx;
}

/// scenarios/lab.yaml's furniture.
inline Scenario lab() {
  Scenario sc;
  sc.box.length_m = 0.838;
  sc.box.width_m = 0.112;
  sc.box.height_m = 0.183;
  sc.goal.size_x_m = 0.180;
  sc.goal.size_y_m = 0.173;
  sc.goal.height_m = 0.15;
  sc.overhead.intrinsics.width_px = 1920;
  sc.overhead.intrinsics.height_px = 1080;
  sc.overhead.intrinsics.hfov_rad = deg(70.0);
  sc.overhead.intrinsics.distortion = Distortion{0.05, -0.02, 0.0, 0.0, 0.0};
  sc.overhead.noise_sd = 2.0;
  sc.eye.hfov_rad = deg(94.0);
  sc.robots = {RobotConfig{0, {}, Rgb8{40, 40, 255}}, RobotConfig{1, {}, Rgb8{255, 40, 200}}};
  return sc;
}

/// Arena 1: 3.658 × 3.353 m, camera beyond the bottom-left corner looking diagonally across.
inline Scenario arena1() {
  Scenario sc = lab();
  sc.arena.name = "arena1";
  sc.arena.width_m = 3.658;
  sc.arena.length_m = 3.353;
  sc.box.pose = Pose2{1.829, 0.60, 0.0};
  sc.goal.pose = Pose2{1.829, 2.90, 0.0};
  sc.robots[0].pose = Pose2{1.549, 0.4686, deg(90)};
  sc.robots[1].pose = Pose2{2.109, 0.4686, deg(90)};
  sc.overhead.position = Vec3{-0.80, -1.80, 2.90};
  sc.overhead.look_at = Vec3{1.10, 1.17, 0.0};
  return sc;
}

/// Arena 2: 6.706 × 2.438 m, camera at the x = 0 end looking down the length.
inline Scenario arena2() {
  Scenario sc = lab();
  sc.arena.name = "arena2";
  sc.arena.width_m = 6.706;
  sc.arena.length_m = 2.438;
  sc.box.pose = Pose2{1.00, 1.219, deg(90)};
  sc.goal.pose = Pose2{6.20, 1.219, 0.0};
  sc.robots[0].pose = Pose2{0.8686, 0.939, 0.0};
  sc.robots[1].pose = Pose2{0.8686, 1.499, 0.0};
  sc.overhead.position = Vec3{-2.20, 1.219, 2.90};
  sc.overhead.look_at = Vec3{1.85, 1.219, 0.0};
  return sc;
}

/// The scenario's configured poses as a snapshot.
inline WorldSnapshot snapshot_of(const Scenario& sc) {
  WorldSnapshot s;
  s.box.pose = sc.box.pose;
  s.goal = sc.goal.pose;
  for (const RobotConfig& r : sc.robots) {
    RobotSnapshot rs;
    rs.id = r.id;
    rs.pose = r.pose;
    rs.top_led = r.top_led;
    s.robots.push_back(rs);
  }
  return s;
}

/// A binary mask of HSV range (OpenCV scale; h_min > h_max wraps through 0).
inline cv::Mat hsv_mask(const cv::Mat& bgr, int h_min, int h_max, int s_min, int v_min) {
  cv::Mat hsv, mask;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  if (h_min <= h_max) {
    cv::inRange(hsv, cv::Scalar(h_min, s_min, v_min), cv::Scalar(h_max, 255, 255), mask);
  } else {
    cv::Mat a, b;
    cv::inRange(hsv, cv::Scalar(h_min, s_min, v_min), cv::Scalar(180, 255, 255), a);
    cv::inRange(hsv, cv::Scalar(0, s_min, v_min), cv::Scalar(h_max, 255, 255), b);
    mask = a | b;
  }
  return mask;
}

struct Blob {
  cv::Point2d centre;  ///< pixel-area centroid, OpenCV pixel-centre convention
  double area_px = 0.0;
};

/// Blobs of a mask, largest first: contours for the outlines, pixel moments for the centroids.
inline std::vector<Blob> blobs(const cv::Mat& mask, double min_area_px) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<Blob> out;
  for (const auto& c : contours) {
    const cv::Rect box = cv::boundingRect(c);
    cv::Mat inside = cv::Mat::zeros(box.size(), CV_8U);
    std::vector<std::vector<cv::Point>> one{c};
    cv::drawContours(inside, one, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(),
                     INT_MAX, -box.tl());
    inside &= mask(box);
    const cv::Moments m = cv::moments(inside, true);
    if (m.m00 < min_area_px) continue;
    out.push_back(Blob{{box.x + m.m10 / m.m00, box.y + m.m01 / m.m00}, m.m00});
  }
  std::sort(out.begin(), out.end(),
            [](const Blob& a, const Blob& b) { return a.area_px > b.area_px; });
  return out;
}

inline cv::Mat eye_bgr(const ImageRgb& img) {
  cv::Mat rgb(img.height_px, img.width_px, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace coop::sim::render::test
