#include "coop/observer/floor_mapper.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/calib3d.hpp>

namespace coop::observer {

FloorMapper::FloorMapper(const CameraCalibration& cal) : cal_(cal) {
  if (!cal.has_floor) throw std::invalid_argument("FloorMapper: the calibration has no floor pose");
  cv::Rodrigues(cal.rvec, r_);
  const cv::Vec3d c = -(r_.t() * cal.tvec);
  centre_ = {c[0], c[1], c[2]};
}

std::optional<cv::Point2d> FloorMapper::pixel_to_floor(cv::Point2d pixel, double height_m) const {
  // Normalised camera coordinates of the undistorted ray (iterated well past the default 5
  // steps: a wide-angle lens far off-centre needs them).
  const std::vector<cv::Point2d> src{pixel};
  std::vector<cv::Point2d> norm;
  cv::undistortPoints(
      src, norm, cal_.camera_matrix, cal_.distortion, cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  const cv::Vec3d ray = r_.t() * cv::Vec3d(norm[0].x, norm[0].y, 1.0);
  if (std::abs(ray[2]) < 1e-12) return std::nullopt;
  const double s = (height_m - centre_.z) / ray[2];
  if (!(s > 0.0)) return std::nullopt;  // the plane is behind the camera along this ray
  return cv::Point2d(centre_.x + s * ray[0], centre_.y + s * ray[1]);
}

cv::Point2d FloorMapper::floor_to_pixel(cv::Point3d point_m) const {
  return floor_to_pixels({point_m})[0];
}

std::vector<cv::Point2d> FloorMapper::floor_to_pixels(
    const std::vector<cv::Point3d>& points_m) const {
  std::vector<cv::Point2d> px;
  cv::projectPoints(points_m, cal_.rvec, cal_.tvec, cal_.camera_matrix, cal_.distortion, px);
  return px;
}

}  // namespace coop::observer
