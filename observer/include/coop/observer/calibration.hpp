// Checkerboard calibration of the Observer's camera: intrinsics and lens distortion from several
// views, the floor plane's pose from one board lying on the floor; saved to and loaded from a
// file (cv::FileStorage: .yaml, .yml, .json or .xml by extension).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace coop::observer {

struct ChessboardSpec {
  cv::Size inner_corners{9, 6};  ///< inner corners per row (width) and per column (height)
  double square_m = 0.025;       ///< side of one square, metres
};

/// Inner corners of a chessboard in an 8-bit grey or BGR image, refined to sub-pixel accuracy
/// (cornerSubPix), in OpenCV's row-major order; empty if the board was not found.
std::vector<cv::Point2f> find_chessboard(const cv::Mat& image, cv::Size inner_corners);

/// The corners in the board's own frame, metres: corner (i, j) of row j is (i·s, j·s, 0).
std::vector<cv::Point3f> chessboard_points(const ChessboardSpec& spec);

/// Where a board lies on the floor. The floor frame is the scenario's world frame (x, y on the
/// floor, z up, metres). The detector may report the corners in either of two orders (the board
/// turned by 180°): check the first corner on an overlay and set `reversed` if needed. Which
/// way the columns run (left or right of the rows) follows from the camera being above the
/// floor: solve_floor_pose finds it when column_sign is 0.
struct FloorBoard {
  ChessboardSpec board;
  cv::Point2d origin_m;   ///< floor position of the first reported corner
  double yaw_rad = 0.0;   ///< direction of the board's rows (corner 0 → 1) from floor +x, CCW
  bool reversed = false;  ///< the reported corners run last-to-first
  /// +1: successive rows lie at yaw + 90° (CCW), −1: at yaw − 90°; 0: whichever puts the
  /// camera above the floor (floor_board_points takes 0 as +1).
  int column_sign = 0;
};

/// Floor-frame positions (z = 0) of a floor board's corners, in the detector's order.
std::vector<cv::Point3f> floor_board_points(const FloorBoard& floor);

struct CameraCalibration {
  cv::Size image_size;
  cv::Matx33d camera_matrix = cv::Matx33d::eye();  ///< K, pixels
  cv::Vec<double, 5> distortion{};                 ///< k1, k2, p1, p2, k3 (OpenCV's model)
  double rms_px = 0.0;        ///< intrinsics: RMS reprojection error over all views, pixels
  int views = 0;              ///< views used for the intrinsics
  bool has_floor = false;     ///< rvec/tvec are set
  cv::Vec3d rvec, tvec;       ///< floor frame → camera frame (x_cam = R·x_floor + t), metres
  double floor_rms_px = 0.0;  ///< RMS reprojection error of the floor board, pixels
};

/// Intrinsics from the corners of several views (calibrateCamera). Throws std::runtime_error
/// with fewer than 3 views.
CameraCalibration calibrate_intrinsics(const std::vector<std::vector<cv::Point2f>>& views,
                                       cv::Size image_size, const ChessboardSpec& spec);

/// The floor plane's pose from one view of a board lying on the floor (solvePnP, iterative, then
/// Levenberg–Marquardt). Returns the column sign used. Throws std::runtime_error if the camera
/// ends up below the floor with the column sign given.
int solve_floor_pose(CameraCalibration& cal, const std::vector<cv::Point2f>& corners,
                     const FloorBoard& floor);

void save_calibration(const CameraCalibration& cal, const std::string& path);

/// Throws std::runtime_error naming the file and the missing or bad key.
CameraCalibration load_calibration(const std::string& path);

}  // namespace coop::observer
