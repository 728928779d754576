#include "coop/observer/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace coop::observer {
namespace {

/// cornerSubPix's window must stay inside one square: a quarter of the corner spacing, at most
/// the usual 11×11.
cv::Size subpix_window(const std::vector<cv::Point2f>& corners, cv::Size pattern) {
  double spacing = std::numeric_limits<double>::max();
  for (int j = 0; j < pattern.height; ++j)
    for (int i = 0; i + 1 < pattern.width; ++i) {
      const auto k = static_cast<std::size_t>(j * pattern.width + i);
      spacing = std::min(spacing, static_cast<double>(cv::norm(corners[k] - corners[k + 1])));
    }
  const int half = std::clamp(static_cast<int>(spacing / 4.0), 2, 5);
  return {half, half};
}

double reprojection_rms(const std::vector<cv::Point3f>& object,
                        const std::vector<cv::Point2f>& image, const CameraCalibration& cal,
                        const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, rvec, tvec, cal.camera_matrix, cal.distortion, projected);
  double sum = 0.0;
  for (std::size_t i = 0; i < image.size(); ++i) {
    const cv::Point2f d = projected[i] - image[i];
    sum += d.dot(d);
  }
  return std::sqrt(sum / static_cast<double>(image.size()));
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

template <typename T>
T read_key(const cv::FileStorage& fs, const std::string& path, const std::string& key) {
  const cv::FileNode node = fs[key];
  if (node.empty()) fail(path, "missing key '" + key + "'");
  T value{};
  try {
    node >> value;
  } catch (const cv::Exception& e) {
    fail(path, "key '" + key + "': " + e.what());
  }
  return value;
}

}  // namespace

std::vector<cv::Point2f> find_chessboard(const cv::Mat& image, cv::Size inner_corners) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 1)
    grey = image;
  else
    throw std::invalid_argument("find_chessboard: need a grey or BGR image");
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(grey, inner_corners, corners, flags)) return {};
  cv::cornerSubPix(grey, corners, subpix_window(corners, inner_corners), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
  return corners;
}

std::vector<cv::Point3f> chessboard_points(const ChessboardSpec& spec) {
  std::vector<cv::Point3f> pts;
  for (int j = 0; j < spec.inner_corners.height; ++j)
    for (int i = 0; i < spec.inner_corners.width; ++i)
      pts.emplace_back(static_cast<float>(i * spec.square_m), static_cast<float>(j * spec.square_m),
                       0.f);
  return pts;
}

std::vector<cv::Point3f> floor_board_points(const FloorBoard& floor) {
  std::vector<cv::Point3f> board = chessboard_points(floor.board);
  if (floor.reversed) std::reverse(board.begin(), board.end());
  const double c = std::cos(floor.yaw_rad), s = std::sin(floor.yaw_rad);
  const double col = floor.column_sign < 0 ? -1.0 : 1.0;
  // Double precision until the end: a corner 5 m from the origin keeps sub-millimetre accuracy.
  std::vector<cv::Point3f> out;
  for (const cv::Point3f& p : board) {
    const double x = floor.origin_m.x + c * p.x - s * col * p.y;
    const double y = floor.origin_m.y + s * p.x + c * col * p.y;
    out.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.f);
  }
  return out;
}

CameraCalibration calibrate_intrinsics(const std::vector<std::vector<cv::Point2f>>& views,
                                       cv::Size image_size, const ChessboardSpec& spec) {
  if (views.size() < 3)
    throw std::runtime_error(
        "calibrate_intrinsics: need at least 3 views with the board found, got " +
        std::to_string(views.size()));
  const std::vector<std::vector<cv::Point3f>> object(views.size(), chessboard_points(spec));
  cv::Mat k, d;
  std::vector<cv::Mat> rvecs, tvecs;
  CameraCalibration cal;
  cal.image_size = image_size;
  // k3 stays 0: a webcam's mild lens does not need it, and a free k3 fitted on boards that
  // miss the image corners bends the corners by centimetres on the floor.
  cal.rms_px = cv::calibrateCamera(object, views, image_size, k, d, rvecs, tvecs, cv::CALIB_FIX_K3);
  cal.camera_matrix = cv::Matx33d(k);
  for (int i = 0; i < 5; ++i) cal.distortion[i] = d.at<double>(i);
  cal.views = static_cast<int>(views.size());
  return cal;
}

int solve_floor_pose(CameraCalibration& cal, const std::vector<cv::Point2f>& corners,
                     const FloorBoard& floor) {
  const std::size_t n = static_cast<std::size_t>(floor.board.inner_corners.area());
  if (corners.size() != n)
    throw std::invalid_argument("solve_floor_pose: " + std::to_string(corners.size()) +
                                " corners for a board of " + std::to_string(n));
  // A board seen in a mirror looks the same: only the camera's side of the plane tells the
  // columns' direction.
  const std::vector<int> signs =
      floor.column_sign == 0 ? std::vector<int>{1, -1} : std::vector<int>{floor.column_sign};
  for (int sign : signs) {
    FloorBoard fb = floor;
    fb.column_sign = sign;
    const std::vector<cv::Point3f> object = floor_board_points(fb);
    cv::Vec3d rvec, tvec;
    if (!cv::solvePnP(object, corners, cal.camera_matrix, cal.distortion, rvec, tvec, false,
                      cv::SOLVEPNP_ITERATIVE))
      throw std::runtime_error("solve_floor_pose: solvePnP found no pose");
    cv::solvePnPRefineLM(object, corners, cal.camera_matrix, cal.distortion, rvec, tvec);
    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    const double camera_z = -(r.t() * tvec)[2];
    if (camera_z <= 0.0) continue;
    cal.rvec = rvec;
    cal.tvec = tvec;
    cal.has_floor = true;
    cal.floor_rms_px = reprojection_rms(object, corners, cal, rvec, tvec);
    return sign;
  }
  throw std::runtime_error("solve_floor_pose: the camera would be below the floor (column_sign " +
                           std::to_string(floor.column_sign) + ")");
}

void save_calibration(const CameraCalibration& cal, const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE);
  } catch (const cv::Exception& e) {
    fail(path, std::string("cannot write: ") + e.what());
  }
  if (!fs.isOpened()) fail(path, "cannot open for writing");
  fs << "image_width" << cal.image_size.width << "image_height" << cal.image_size.height;
  fs << "camera_matrix" << cv::Mat(cal.camera_matrix);
  fs << "distortion" << cv::Mat(cal.distortion).t();
  fs << "rms_px" << cal.rms_px << "views" << cal.views;
  fs << "has_floor" << static_cast<int>(cal.has_floor);
  fs << "rvec" << cv::Mat(cal.rvec).t() << "tvec" << cv::Mat(cal.tvec).t();
  fs << "floor_rms_px" << cal.floor_rms_px;
}

CameraCalibration load_calibration(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    fail(path, std::string("not a calibration file: ") + e.what());
  }
  if (!fs.isOpened()) fail(path, "cannot open");
  CameraCalibration cal;
  cal.image_size = {read_key<int>(fs, path, "image_width"),
                    read_key<int>(fs, path, "image_height")};
  auto mat = [&](const std::string& key, int n) {
    const cv::Mat m = read_key<cv::Mat>(fs, path, key);
    if (m.total() != static_cast<std::size_t>(n))
      fail(path, "key '" + key + "' needs " + std::to_string(n) + " numbers");
    cv::Mat out;
    m.reshape(1, 1).convertTo(out, CV_64F);
    return out;
  };
  const cv::Mat k = mat("camera_matrix", 9), d = mat("distortion", 5);
  for (int i = 0; i < 9; ++i) cal.camera_matrix.val[i] = k.at<double>(i);
  for (int i = 0; i < 5; ++i) cal.distortion[i] = d.at<double>(i);
  cal.rms_px = read_key<double>(fs, path, "rms_px");
  cal.views = read_key<int>(fs, path, "views");
  cal.has_floor = read_key<int>(fs, path, "has_floor") != 0;
  if (cal.has_floor) {
    const cv::Mat r = mat("rvec", 3), t = mat("tvec", 3);
    for (int i = 0; i < 3; ++i) {
      cal.rvec[i] = r.at<double>(i);
      cal.tvec[i] = t.at<double>(i);
    }
    cal.floor_rms_px = read_key<double>(fs, path, "floor_rms_px");
  }
  if (cal.image_size.width <= 0 || cal.image_size.height <= 0)
    fail(path, "image size must be positive");
  return cal;
}

}  // namespace coop::observer
