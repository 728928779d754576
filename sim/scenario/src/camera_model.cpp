#include "coop/sim/camera_model.hpp"

#include <cmath>

namespace coop::sim {
namespace {

using V = std::array<double, 3>;

V cross(const V& a, const V& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

double norm(const V& a) {
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

V normalised(const V& a) {
  const double n = norm(a);
  return {a[0] / n, a[1] / n, a[2] / n};
}

// d/dr of r(1 + k1 r² + k2 r⁴ + k3 r⁶).
double radial_slope(const Distortion& d, double r) {
  const double s = r * r;
  return 1.0 + s * (3.0 * d.k1 + s * (5.0 * d.k2 + s * 7.0 * d.k3));
}

}  // namespace

PinholeIntrinsics resolve_intrinsics(const Intrinsics& in) {
  PinholeIntrinsics out;
  if (in.fx_px > 0.0) {
    out.fx_px = in.fx_px;
    out.fy_px = in.fy_px > 0.0 ? in.fy_px : in.fx_px;
    out.cx_px = in.cx_px;
    out.cy_px = in.cy_px;
  } else {
    out.fx_px = 0.5 * in.width_px / std::tan(0.5 * in.hfov_rad);
    out.fy_px = out.fx_px;
    // Pixel centres at whole coordinates (OpenCV), as the renderer does.
    out.cx_px = 0.5 * (in.width_px - 1);
    out.cy_px = 0.5 * (in.height_px - 1);
  }
  return out;
}

std::array<double, 9> camera_rotation(const Vec3& position, const Vec3& look_at) {
  V forward{look_at.x - position.x, look_at.y - position.y, look_at.z - position.z};
  if (norm(forward) < 1e-12) forward = {0.0, 0.0, -1.0};
  forward = normalised(forward);
  // Image up follows world +z; straight down it follows world +y instead.
  V right = cross(forward, V{0.0, 0.0, 1.0});
  if (norm(right) < 1e-9) right = cross(forward, V{0.0, 1.0, 0.0});
  right = normalised(right);
  const V down = cross(forward, right);
  return {right[0], right[1],   right[2],   down[0],   down[1],
          down[2],  forward[0], forward[1], forward[2]};
}

std::array<double, 2> distort(const Distortion& d, double x, double y) {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

double radial_monotonic_limit(const Distortion& d, double r_limit) {
  // Coarse march for the first non-positive slope, then bisection.
  constexpr int kSteps = 4000;
  double previous = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    const double r = r_limit * i / kSteps;
    if (radial_slope(d, r) <= 0.0) {
      double lo = previous, hi = r;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (radial_slope(d, mid) > 0.0 ? lo : hi) = mid;
      }
      return lo;
    }
    previous = r;
  }
  return r_limit;
}

CameraProjector::CameraProjector(const OverheadCameraConfig& camera)
    : position_(camera.position),
      rotation_(camera_rotation(camera.position, camera.look_at)),
      k_(resolve_intrinsics(camera.intrinsics)),
      distortion_(camera.intrinsics.distortion),
      max_radius_(radial_monotonic_limit(camera.intrinsics.distortion, 60.0)) {}  // ≈ 89° off axis

std::optional<std::array<double, 2>> CameraProjector::project(const Vec3& world) const {
  const auto& r = rotation_;
  const double dx = world.x - position_.x, dy = world.y - position_.y, dz = world.z - position_.z;
  const double xc = r[0] * dx + r[1] * dy + r[2] * dz;
  const double yc = r[3] * dx + r[4] * dy + r[5] * dz;
  const double zc = r[6] * dx + r[7] * dy + r[8] * dz;
  if (zc <= 1e-9) return std::nullopt;
  const double x = xc / zc, y = yc / zc;
  if (std::hypot(x, y) > max_radius_) return std::nullopt;
  const auto xy = distort(distortion_, x, y);
  return std::array<double, 2>{k_.fx_px * xy[0] + k_.cx_px, k_.fy_px * xy[1] + k_.cy_px};
}

std::optional<std::array<double, 2>> project_to_image(const OverheadCameraConfig& camera,
                                                      const Vec3& world) {
  return CameraProjector(camera).project(world);
}

bool inside_image(const Intrinsics& intrinsics, const std::array<double, 2>& pixel) {
  return pixel[0] >= 0.0 && pixel[0] <= intrinsics.width_px && pixel[1] >= 0.0 &&
         pixel[1] <= intrinsics.height_px;
}

}  // namespace coop::sim
