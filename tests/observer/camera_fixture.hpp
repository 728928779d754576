// An analytic Observer camera: known K, distortion and pose, for checks that need ground truth.
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "coop/observer/calibration.hpp"

namespace coop::observer::testing {

/// Camera at `eye` looking at `target` (floor frame, z up); image x right, y down.
inline CameraCalibration look_at_camera(cv::Vec3d eye, cv::Vec3d target, double fx_px = 1371.0,
                                        cv::Vec<double, 5> dist = {0.08, -0.12, 0.0005, -0.0003,
                                                                   0.03},
                                        cv::Size size = {1920, 1080}) {
  const cv::Vec3d f = cv::normalize(target - eye);
  const cv::Vec3d right = cv::normalize(f.cross(cv::Vec3d(0, 0, 1)));
  const cv::Vec3d down = f.cross(right);
  cv::Matx33d r(right[0], right[1], right[2], down[0], down[1], down[2], f[0], f[1], f[2]);
  CameraCalibration cal;
  cal.image_size = size;
  cal.camera_matrix =
      cv::Matx33d(fx_px, 0, size.width / 2.0 - 0.5, 0, fx_px, size.height / 2.0 - 0.5, 0, 0, 1);
  cal.distortion = dist;
  cv::Mat rvec;
  cv::Rodrigues(cv::Mat(r), rvec);
  cal.rvec = cv::Vec3d(rvec);
  cal.tvec = -(r * eye);
  cal.has_floor = true;
  return cal;
}

inline std::vector<cv::Point2f> project(const CameraCalibration& cal,
                                        const std::vector<cv::Point3f>& pts) {
  std::vector<cv::Point2f> px;
  cv::projectPoints(pts, cal.rvec, cal.tvec, cal.camera_matrix, cal.distortion, px);
  return px;
}

}  // namespace coop::observer::testing
