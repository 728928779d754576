#include "coop/sim/render/camera_model.hpp"

#include "coop/sim/render/eye_lens.hpp"

#include <algorithm>
#include <array>

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "coop/sim/camera_model.hpp"
#include "coop/sim/geometry.hpp"

namespace coop::sim::render {
namespace {

cv::Vec3d vec(const Vec3& p) {
  return {p.x, p.y, p.z};
}

void set_pose(CameraModel& cam, const cv::Matx33d& R, const Vec3& position) {
  cam.R = R;
  cam.position = position;
  cam.tvec = -(R * vec(position));
  cv::Rodrigues(cv::Mat(R), cam.rvec);
}

// Distance from a floor point to an oriented rectangle (centre pose, half sizes); 0 inside.
double rect_distance(Vec2 p, const Pose2& centre, double hx, double hy) {
  const double c = std::cos(centre.theta), s = std::sin(centre.theta);
  const double dx = p.x - centre.x, dy = p.y - centre.y;
  const double lx = std::abs(c * dx + s * dy) - hx, ly = std::abs(-s * dx + c * dy) - hy;
  return std::hypot(std::max(lx, 0.0), std::max(ly, 0.0));
}

}  // namespace

cv::Vec3d CameraModel::to_camera(const Vec3& p) const {
  return R * vec(p) + tvec;
}

cv::Point2d CameraModel::project(const Vec3& p) const {
  std::vector<cv::Point3d> world{cv::Point3d(p.x, p.y, p.z)};
  std::vector<cv::Point2d> image;
  cv::projectPoints(world, rvec, tvec, K, dist, image);
  return image[0];
}

cv::Point2d CameraModel::project_pinhole(const Vec3& p) const {
  const cv::Vec3d c = to_camera(p);
  return {K(0, 0) * c[0] / c[2] + K(0, 2), K(1, 1) * c[1] / c[2] + K(1, 2)};
}

bool CameraModel::has_distortion() const {
  return cv::countNonZero(dist) > 0;
}

cv::Matx33d look_at_rotation(const Vec3& position, const Vec3& look_at) {
  const std::array<double, 9> r = camera_rotation(position, look_at);
  return cv::Matx33d(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]);
}

CameraModel overhead_camera_model(const OverheadCameraConfig& config) {
  const Intrinsics& in = config.intrinsics;
  CameraModel cam;
  cam.width_px = in.width_px;
  cam.height_px = in.height_px;
  const PinholeIntrinsics k = resolve_intrinsics(in);
  cam.K = cv::Matx33d(k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0);
  const Distortion& d = in.distortion;
  cam.dist = (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
  set_pose(cam, look_at_rotation(config.position, config.look_at), config.position);
  cam.near_m = 0.05;
  cam.far_m = 60.0;
  return cam;
}

Vec3 eye_position(const EyeCameraConfig& eye, const RobotModel& model, const Pose2& robot_pose) {
  return Vec3{robot_pose.x + model.body_radius_m * std::cos(robot_pose.theta),
              robot_pose.y + model.body_radius_m * std::sin(robot_pose.theta), eye.height_m};
}

CameraModel eye_camera_model(const EyeCameraConfig& eye, const RobotModel& model,
                             const Pose2& robot_pose) {
  CameraModel cam;
  const EyeSource src = eye_source(eye);
  cam.width_px = src.size.width;
  cam.height_px = src.size.height;
  const double f = src.focal_px;
  cam.K = cv::Matx33d(f, 0.0, 0.5 * (cam.width_px - 1), 0.0, f, 0.5 * (cam.height_px - 1), 0.0, 0.0,
                      1.0);
  const double c = std::cos(robot_pose.theta), s = std::sin(robot_pose.theta);
  // x right, y down, z forward; level with the floor.
  const cv::Matx33d R(s, -c, 0.0, 0.0, 0.0, -1.0, c, s, 0.0);
  set_pose(cam, R, eye_position(eye, model, robot_pose));
  cam.near_m = eye.near_m;
  cam.far_m = 40.0;
  return cam;
}

bool eye_blocked(const Scenario& sc, const WorldSnapshot& snap, int robot_index) {
  const RobotSnapshot& me = snap.robots.at(static_cast<std::size_t>(robot_index));
  const Vec3 e3 = eye_position(sc.eye, sc.robot_model, me.pose);
  const Vec2 e{e3.x, e3.y};
  const double near = sc.eye.near_m;
  const BoxConfig& box = sc.box;
  if (rect_distance(e, snap.box.pose, 0.5 * box.length_m, 0.5 * box.width_m) < near) return true;
  if (box.markers.kind == MarkerKind::kCube) {
    const double s = box.markers.size_m, along = 0.5 * box.length_m + 0.5 * s;
    for (double sign : {1.0, -1.0}) {
      const Vec2 c = to_world(snap.box.pose, sign * along, 0.0);
      if (rect_distance(e, Pose2{c.x, c.y, snap.box.pose.theta}, 0.5 * s, 0.5 * s) < near)
        return true;
    }
  }
  if (rect_distance(e, snap.goal, 0.5 * sc.goal.size_x_m, 0.5 * sc.goal.size_y_m) < near)
    return true;
  for (std::size_t i = 0; i < snap.robots.size(); ++i) {
    if (static_cast<int>(i) == robot_index) continue;
    const Pose2& p = snap.robots[i].pose;
    if (std::hypot(e.x - p.x, e.y - p.y) - sc.robot_model.body_radius_m < near) return true;
  }
  if (sc.arena.walls) {
    const double wall =
        std::min(std::min(e.x, sc.arena.width_m - e.x), std::min(e.y, sc.arena.length_m - e.y));
    if (wall < near) return true;
  }
  return false;
}

}  // namespace coop::sim::render
