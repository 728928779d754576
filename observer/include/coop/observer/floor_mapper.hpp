// Image pixels ↔ floor metres through a calibrated camera: undistort, then intersect the pixel's
// ray with a horizontal plane. Used for the metrics only; the robots never see world coordinates.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/observer/calibration.hpp"

namespace coop::observer {

class FloorMapper {
 public:
  /// Throws std::invalid_argument if the calibration has no floor pose.
  explicit FloorMapper(const CameraCalibration& cal);

  /// Floor-frame (x, y), metres, where the pixel's ray meets the plane z = height_m (0 = the
  /// floor; a marker on the box top is at the box height: mapping it to z = 0 would be off by
  /// the parallax). Empty if the ray never reaches the plane in front of the camera.
  std::optional<cv::Point2d> pixel_to_floor(cv::Point2d pixel, double height_m = 0.0) const;

  /// The pixel where a floor-frame point (metres) appears, lens distortion included.
  cv::Point2d floor_to_pixel(cv::Point3d point_m) const;
  cv::Point2d floor_to_pixel(cv::Point2d floor_m) const {
    return floor_to_pixel({floor_m.x, floor_m.y, 0.0});
  }
  /// The same for many points in one projection.
  std::vector<cv::Point2d> floor_to_pixels(const std::vector<cv::Point3d>& points_m) const;

  /// The camera's optical centre in the floor frame, metres.
  cv::Point3d camera_position() const { return centre_; }

 private:
  CameraCalibration cal_;
  cv::Matx33d r_;  ///< floor → camera rotation
  cv::Point3d centre_;
};

}  // namespace coop::observer
