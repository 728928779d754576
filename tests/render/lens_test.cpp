// The lens map built row by row, and the noise field's reach, equal what the whole-frame
// constructions they replaced give.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "coop/sim/render/camera_model.hpp"
#include "lens.hpp"
#include "render_fixture.hpp"

namespace coop::sim::render::test {
namespace {

struct ReferenceMap {
  cv::Mat map1, map2;
  cv::Matx33d K;
  cv::Size size;
};

// The earlier construction: two frame-sized float maps, minMaxLoc, += the shift, convertMaps.
ReferenceMap whole_frame_map(const CameraModel& camera) {
  const int w = camera.width_px, h = camera.height_px;
  const double fx = camera.K(0, 0), fy = camera.K(1, 1);
  const double cx = camera.K(0, 2), cy = camera.K(1, 2);
  cv::Mat ux(h, w, CV_32F), uy(h, w, CV_32F);
  constexpr int kStep = LensWarp::kStep;
  const int gw = (w - 1) / kStep + 2, gh = (h - 1) / kStep + 2;
  cv::Mat gx(gh, gw, CV_64F), gy(gh, gw, CV_64F);
  for (int j = 0; j < gh; ++j) {
    cv::Point2d guess((0 - cx) / fx, (j * kStep - cy) / fy);
    for (int i = 0; i < gw; ++i) {
      const cv::Point2d target((i * kStep - cx) / fx, (j * kStep - cy) / fy);
      guess = undistort_normalised(target, guess, camera.dist);
      gx.at<double>(j, i) = fx * guess.x;
      gy.at<double>(j, i) = fy * guess.y;
    }
  }
  for (int v = 0; v < h; ++v) {
    const int j = v / kStep;
    const double b = static_cast<double>(v - j * kStep) / kStep;
    for (int u = 0; u < w; ++u) {
      const int i = u / kStep;
      const double a = static_cast<double>(u - i * kStep) / kStep;
      auto lerp2 = [&](const cv::Mat& g) {
        const double top = (1 - a) * g.at<double>(j, i) + a * g.at<double>(j, i + 1);
        const double bottom = (1 - a) * g.at<double>(j + 1, i) + a * g.at<double>(j + 1, i + 1);
        return (1 - b) * top + b * bottom;
      };
      ux.at<float>(v, u) = static_cast<float>(lerp2(gx));
      uy.at<float>(v, u) = static_cast<float>(lerp2(gy));
    }
  }
  double u_min, u_max, v_min, v_max;
  cv::minMaxLoc(ux, &u_min, &u_max);
  cv::minMaxLoc(uy, &v_min, &v_max);
  const double new_cx = std::ceil(-u_min + 2.0), new_cy = std::ceil(-v_min + 2.0);
  ReferenceMap out;
  out.size = cv::Size(static_cast<int>(std::ceil(new_cx + u_max + 2.0)) + 1,
                      static_cast<int>(std::ceil(new_cy + v_max + 2.0)) + 1);
  const double sx = new_cx + (cx - std::floor(cx)), sy = new_cy + (cy - std::floor(cy));
  out.K = cv::Matx33d(fx, 0.0, sx, 0.0, fy, sy, 0.0, 0.0, 1.0);
  ux += sx;
  uy += sy;
  cv::convertMaps(ux, uy, out.map1, out.map2, CV_16SC2);
  return out;
}

// The smallest tile-aligned frame rectangle holding every pixel whose taps touch r.
cv::Rect affected_by_scan(const ReferenceMap& m, const cv::Rect& r, int tile) {
  int x0 = INT_MAX, y0 = INT_MAX, x1 = INT_MIN, y1 = INT_MIN;
  for (int v = 0; v < m.map1.rows; ++v) {
    for (int u = 0; u < m.map1.cols; ++u) {
      const cv::Vec2s p = m.map1.at<cv::Vec2s>(v, u);
      const int tx0 = std::clamp<int>(p[0], 0, m.size.width - 1);
      const int ty0 = std::clamp<int>(p[1], 0, m.size.height - 1);
      const int tx1 = std::clamp<int>(p[0] + 1, 0, m.size.width - 1);
      const int ty1 = std::clamp<int>(p[1] + 1, 0, m.size.height - 1);
      if (tx1 < r.x || tx0 >= r.x + r.width || ty1 < r.y || ty0 >= r.y + r.height) continue;
      x0 = std::min(x0, u / tile);
      y0 = std::min(y0, v / tile);
      x1 = std::max(x1, u / tile);
      y1 = std::max(y1, v / tile);
    }
  }
  if (x0 > x1) return cv::Rect();
  return cv::Rect(x0 * tile, y0 * tile, (x1 - x0 + 1) * tile, (y1 - y0 + 1) * tile) &
         cv::Rect(0, 0, m.map1.cols, m.map1.rows);
}

void expect_same_map(int width, int height, const Distortion& d) {
  Scenario sc = lab();
  sc.overhead.intrinsics.width_px = width;
  sc.overhead.intrinsics.height_px = height;
  sc.overhead.intrinsics.distortion = d;
  const CameraModel camera = overhead_camera_model(sc.overhead);
  const LensWarp lens(camera);
  const ReferenceMap ref = whole_frame_map(camera);
  const std::string what = std::to_string(width) + "x" + std::to_string(height);
  ASSERT_FALSE(lens.identity()) << what;
  EXPECT_EQ(lens.pinhole_size(), ref.size) << what;
  EXPECT_EQ(cv::norm(cv::Mat(lens.pinhole_K()), cv::Mat(ref.K), cv::NORM_INF), 0.0) << what;
  ASSERT_EQ(lens.map1().size(), ref.map1.size()) << what;
  ASSERT_EQ(lens.map1().type(), ref.map1.type()) << what;
  ASSERT_EQ(lens.map2().type(), ref.map2.type()) << what;
  EXPECT_EQ(cv::norm(lens.map1(), ref.map1, cv::NORM_INF), 0.0) << what;
  EXPECT_EQ(cv::norm(lens.map2(), ref.map2, cv::NORM_INF), 0.0) << what;
  // The tap bounds gathered row by row answer as a scan of the whole map does.
  const cv::Size s = ref.size;
  for (const cv::Rect& r : {cv::Rect(0, 0, 5, 5), cv::Rect(s.width / 3, s.height / 2, 40, 17),
                            cv::Rect(s.width - 9, s.height - 30, 9, 30), cv::Rect(0, 0, 1, 1)})
    EXPECT_EQ(lens.affected(r), affected_by_scan(ref, r, 16)) << what << " " << r;
}

TEST(LensWarp, RowByRowMapEqualsTheWholeFrameMap) {
  expect_same_map(1920, 1080, Distortion{0.05, -0.02, 0.0, 0.0, 0.0});  // the lab's lens
  expect_same_map(641, 479, Distortion{-0.28, 0.09, 0.001, -0.002, -0.01});
  expect_same_map(333, 250, Distortion{0.12, 0.0, 0.0, 0.003, 0.0});
}

// The noise's reach up and down, taken from the rows as they are drawn, is the reach of the
// whole rounded field.
TEST(SensorNoise, ReachIsTheRoundedFieldsExtremes) {
  const cv::Size frame(1920, 1080);
  for (const double sd : {0.2, 2.0, 9.0}) {
    for (const std::uint64_t seed : {3ULL, 17ULL}) {
      const SensorNoise noise(frame, sd, seed);
      cv::Mat field(frame.height + 64, frame.width + 64, CV_32FC3), rounded;
      cv::RNG(seed ^ 0x9E3779B97F4A7C15ULL).fill(field, cv::RNG::NORMAL, 0.0, sd);
      field.convertTo(rounded, CV_8SC3);
      double lo = 0.0, hi = 0.0;
      cv::minMaxLoc(rounded.reshape(1), &lo, &hi);
      EXPECT_EQ(noise.up(), std::max(0, static_cast<int>(hi))) << "sd " << sd << " seed " << seed;
      EXPECT_EQ(noise.down(), std::max(0, -static_cast<int>(lo)))
          << "sd " << sd << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace coop::sim::render::test
