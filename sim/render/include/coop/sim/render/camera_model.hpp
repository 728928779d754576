// The camera models the renderer draws with, in OpenCV's conventions, so that tests, the
// checkerboard calibration and the metrics can project world points themselves.
#pragma once

#include <opencv2/core.hpp>

#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"

namespace coop::sim::render {

/// A pinhole camera with OpenCV's lens model. Camera frame: x right, y down, z forward.
/// Pixel coordinates: the centre of the top-left pixel is (0, 0) (OpenCV's convention).
struct CameraModel {
  int width_px = 0;
  int height_px = 0;
  cv::Matx33d K = cv::Matx33d::eye();           ///< camera matrix
  cv::Mat dist = cv::Mat::zeros(1, 5, CV_64F);  ///< k1, k2, p1, p2, k3 (1×5, CV_64F)
  cv::Matx33d R = cv::Matx33d::eye();           ///< world → camera rotation
  cv::Vec3d rvec;                               ///< Rodrigues vector of R
  cv::Vec3d tvec;                               ///< world → camera translation, metres
  Vec3 position;                                ///< camera centre in the world, metres
  double near_m = 0.05;                         ///< near clipping plane, metres
  double far_m = 60.0;                          ///< far clipping plane, metres

  /// World point (metres) → camera frame (metres).
  cv::Vec3d to_camera(const Vec3& p) const;
  /// World point → pixel, with the lens distortion (same as cv::projectPoints).
  cv::Point2d project(const Vec3& p) const;
  /// World point → pixel without distortion (the ideal pinhole image).
  cv::Point2d project_pinhole(const Vec3& p) const;
  bool has_distortion() const;
};

/// The world → camera rotation of a camera at `position` looking at `look_at` (the loader's
/// camera_rotation as a cv::Matx33d).
cv::Matx33d look_at_rotation(const Vec3& position, const Vec3& look_at);

/// The Observer's webcam, with the scenario loader's intrinsics and pose (coop/sim/
/// camera_model.hpp), so the frames obey the same camera the loader checks.
CameraModel overhead_camera_model(const OverheadCameraConfig& config);

/// Where a robot's eye sits: at the front of the body (body radius along the heading),
/// eye.height_m above the floor, looking forward, level.
Vec3 eye_position(const EyeCameraConfig& eye, const RobotModel& model, const Pose2& robot_pose);

/// The pinhole a robot's eye is drawn through: square pixels, centred, no distortion; for a
/// pinhole lens the eye image itself (fx from eye.hfov_rad), for a wide-angle lens the wider
/// source that EyeLensMap remaps (eye_lens.hpp).
CameraModel eye_camera_model(const EyeCameraConfig& eye, const RobotModel& model,
                             const Pose2& robot_pose);

/// True when robot `robot_index`'s lens is within the eye's near plane of the box, its cubes,
/// the goal, a wall or another robot: the real camera sees black there (SceneRenderer draws
/// kBlockedEyeColour; the projected eye reads dark).
bool eye_blocked(const Scenario& scenario, const WorldSnapshot& snapshot, int robot_index);

}  // namespace coop::sim::render
