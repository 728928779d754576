// The camera model the loader's checks use.
#include <gtest/gtest.h>

#include <cmath>

#include "coop/sim/camera_model.hpp"

namespace coop::sim {
namespace {

TEST(CameraModel, IntrinsicsFromFov) {
  Intrinsics in;
  in.width_px = 1000;
  in.height_px = 500;
  in.hfov_rad = 2.0 * std::atan(0.5);  // fx = 500/0.5 = 1000
  const PinholeIntrinsics k = resolve_intrinsics(in);
  EXPECT_NEAR(k.fx_px, 1000.0, 1e-9);
  EXPECT_NEAR(k.fy_px, 1000.0, 1e-9);
  EXPECT_DOUBLE_EQ(k.cx_px, 499.5);
  EXPECT_DOUBLE_EQ(k.cy_px, 249.5);
}

// Looking along +y, horizontally: world x is image right, world z image up.
TEST(CameraModel, AxesFollowOpenCv) {
  OverheadCameraConfig cam;
  cam.position = {0.0, 0.0, 1.0};
  cam.look_at = {0.0, 5.0, 1.0};
  cam.intrinsics.width_px = 1000;
  cam.intrinsics.height_px = 500;
  cam.intrinsics.hfov_rad = 2.0 * std::atan(0.5);
  const auto centre = *project_to_image(cam, {0.0, 2.0, 1.0});
  EXPECT_NEAR(centre[0], 499.5, 1e-9);
  EXPECT_NEAR(centre[1], 249.5, 1e-9);
  const auto right_up = *project_to_image(cam, {0.2, 2.0, 1.2});
  EXPECT_NEAR(right_up[0], 499.5 + 1000.0 * 0.1, 1e-9);
  EXPECT_NEAR(right_up[1], 249.5 - 1000.0 * 0.1, 1e-9);
  EXPECT_FALSE(project_to_image(cam, {0.0, -1.0, 1.0}).has_value());  // behind
}

// Straight down, image up is world +y.
TEST(CameraModel, StraightDown) {
  OverheadCameraConfig cam;
  cam.position = {1.0, 1.0, 2.0};
  cam.look_at = {1.0, 1.0, 0.0};
  const auto up = *project_to_image(cam, {1.0, 1.5, 0.0});
  const auto right = *project_to_image(cam, {1.5, 1.0, 0.0});
  const PinholeIntrinsics k = resolve_intrinsics(cam.intrinsics);
  EXPECT_LT(up[1], k.cy_px);
  EXPECT_NEAR(up[0], k.cx_px, 1e-9);
  EXPECT_GT(right[0], k.cx_px);
}

TEST(CameraModel, DistortionMatchesOpenCvFormula) {
  Distortion d{0.1, 0.01, 0.001, 0.002, 0.0005};
  const double x = 0.3, y = -0.2, r2 = x * x + y * y;
  const double radial = 1 + 0.1 * r2 + 0.01 * r2 * r2 + 0.0005 * r2 * r2 * r2;
  const auto out = distort(d, x, y);
  EXPECT_NEAR(out[0], x * radial + 2 * 0.001 * x * y + 0.002 * (r2 + 2 * x * x), 1e-15);
  EXPECT_NEAR(out[1], y * radial + 0.001 * (r2 + 2 * y * y) + 2 * 0.002 * x * y, 1e-15);
}

TEST(CameraModel, MonotonicLimit) {
  // r(1 + k1 r²) with k1 < 0 turns at r = 1/sqrt(-3 k1).
  EXPECT_NEAR(radial_monotonic_limit(Distortion{-0.6, 0, 0, 0, 0}, 10.0), 1 / std::sqrt(1.8), 1e-9);
  EXPECT_DOUBLE_EQ(radial_monotonic_limit(Distortion{0.05, 0, 0, 0, 0}, 10.0), 10.0);
}

}  // namespace
}  // namespace coop::sim
