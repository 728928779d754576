// coop-calibrate: a folder of checkerboard images → intrinsics and distortion (calibrateCamera);
// with one image of a board lying on the floor → the floor plane's pose (solvePnP). Writes a
// calibration file that coop-observe, the metrics and FloorMapper read.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "coop/observer/calibration.hpp"
#include "coop/observer/floor_mapper.hpp"
#include "coop/platform/math.hpp"
#include "coop_args.hpp"
#include "coop_tool.hpp"

namespace {

namespace fs = std::filesystem;
using namespace coop::observer;

const char* kUsage =
    "usage: coop-calibrate --images DIR --pattern WxH --square M --out FILE [floor options]\n"
    "  --images DIR         checkerboard photos or rendered boards (.png/.jpg/.bmp)\n"
    "  --pattern WxH        inner corners per row x per column, e.g. 9x6\n"
    "  --square M           square side, metres\n"
    "  --out FILE           calibration file (.yaml, .json or .xml)\n"
    "  --floor-image FILE   an image of a board lying on the floor (may be one of DIR's)\n"
    "  --floor-origin X,Y   floor position (metres) of the board's first detected corner\n"
    "  --floor-yaw DEG      direction of the board's rows on the floor, CCW from +x (default 0)\n"
    "  --floor-pattern WxH  the floor board's inner corners (default: --pattern)\n"
    "  --floor-square M     the floor board's square side (default: --square)\n"
    "  --floor-reversed     the detector reports the floor board's corners last-to-first\n"
    "  --overlay FILE       the floor image with its corners drawn, corner 0 circled\n";

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "coop-calibrate: " << what << "\n" << kUsage;
  std::exit(2);
}

cv::Size parse_pattern(const std::string& s, const std::string& key) {
  std::string lower = s;
  std::replace(lower.begin(), lower.end(), 'X', 'x');
  const auto wh = coop::tool::split_pair(key, lower, 'x', "WxH, e.g. 9x6");
  return {static_cast<int>(coop::tool::parse_integer(key, wh.first, 2, 1000)),
          static_cast<int>(coop::tool::parse_integer(key, wh.second, 2, 1000))};
}

cv::Point2d parse_point(const std::string& s, const std::string& key) {
  const auto xy = coop::tool::split_pair(key, s, ',', "X,Y in metres");
  return {coop::tool::parse_number(key, xy.first), coop::tool::parse_number(key, xy.second)};
}

struct Args {
  std::string images, out, floor_image, overlay;
  cv::Size pattern, floor_pattern;
  double square = 0.0, floor_square = 0.0, floor_yaw_deg = 0.0;
  bool has_origin = false, reversed = false;
  cv::Point2d origin;
};

Args parse_words(coop::tool::Args& words) {
  using coop::tool::parse_positive;
  Args a;
  while (!words.done()) {
    const std::string k = words.next();
    coop::tool::exit_if_help_or_version(k, "coop-calibrate", kUsage);
    if (k == "--images")
      a.images = words.value(k);
    else if (k == "--pattern")
      a.pattern = parse_pattern(words.value(k), k);
    else if (k == "--square")
      a.square = parse_positive(k, words.value(k));
    else if (k == "--out")
      a.out = words.value(k);
    else if (k == "--floor-image")
      a.floor_image = words.value(k);
    else if (k == "--floor-pattern")
      a.floor_pattern = parse_pattern(words.value(k), k);
    else if (k == "--floor-square")
      a.floor_square = parse_positive(k, words.value(k));
    else if (k == "--floor-reversed")
      a.reversed = true;
    else if (k == "--overlay")
      a.overlay = words.value(k);
    else if (k == "--floor-yaw")
      a.floor_yaw_deg = coop::tool::parse_number(k, words.value(k));
    else if (k == "--floor-origin") {
      a.origin = parse_point(words.value(k), k);
      a.has_origin = true;
    } else
      throw coop::tool::UsageError("unknown option " + k);
  }
  return a;
}

Args parse(int argc, char** argv) {
  Args a = coop::tool::parse_or_fail(argc, argv, parse_words, usage_error);
  if (a.images.empty() || a.out.empty() || a.pattern.width == 0 || a.square == 0.0)
    usage_error("--images, --pattern, --square and --out are required");
  if (!a.floor_image.empty() && !a.has_origin) usage_error("--floor-image needs --floor-origin");
  if (a.floor_pattern.width == 0) a.floor_pattern = a.pattern;
  if (a.floor_square == 0.0) a.floor_square = a.square;
  return a;
}

std::vector<std::string> image_files(const std::string& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": not a folder");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp"))
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(dir + ": no .png/.jpg/.bmp images");
  return files;
}

cv::Mat read_image(const std::string& path) {
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error(path + ": cannot read the image");
  return img;
}

int run(const Args& a) {
  std::vector<std::vector<cv::Point2f>> views;
  cv::Size size;
  for (const std::string& f : image_files(a.images)) {
    const cv::Mat img = read_image(f);
    if (size.width == 0) size = img.size();
    if (img.size() != size)
      throw std::runtime_error(f + ": image size differs from the first image's");
    std::vector<cv::Point2f> corners = find_chessboard(img, a.pattern);
    std::cout << (corners.empty() ? "  no board  " : "  board     ") << f << "\n";
    if (!corners.empty()) views.push_back(std::move(corners));
  }
  const ChessboardSpec spec{a.pattern, a.square};
  CameraCalibration cal = calibrate_intrinsics(views, size, spec);
  std::printf("intrinsics from %d views: RMS reprojection error %.4f px\n", cal.views, cal.rms_px);
  std::printf("  fx %.2f fy %.2f cx %.2f cy %.2f px\n", cal.camera_matrix(0, 0),
              cal.camera_matrix(1, 1), cal.camera_matrix(0, 2), cal.camera_matrix(1, 2));
  std::printf("  k1 %.5f k2 %.5f p1 %.5f p2 %.5f k3 %.5f\n", cal.distortion[0], cal.distortion[1],
              cal.distortion[2], cal.distortion[3], cal.distortion[4]);

  if (!a.floor_image.empty()) {
    const cv::Mat img = read_image(a.floor_image);
    if (img.size() != size)
      throw std::runtime_error(a.floor_image + ": size differs from the calibration images'");
    const std::vector<cv::Point2f> corners = find_chessboard(img, a.floor_pattern);
    if (corners.empty()) throw std::runtime_error(a.floor_image + ": no floor board found");
    const FloorBoard floor{ChessboardSpec{a.floor_pattern, a.floor_square}, a.origin,
                           a.floor_yaw_deg * coop::kPi / 180.0, a.reversed};
    const int sign = solve_floor_pose(cal, corners, floor);
    const cv::Point3d c = FloorMapper(cal).camera_position();
    std::printf(
        "floor pose: RMS reprojection error %.4f px; camera at (%.3f, %.3f, %.3f) m; board rows "
        "at %.1f deg, columns at %+.0f deg from them\n",
        cal.floor_rms_px, c.x, c.y, c.z, a.floor_yaw_deg, 90.0 * sign);
    if (!a.overlay.empty()) {
      cv::Mat over = img.clone();
      cv::drawChessboardCorners(over, a.floor_pattern, corners, true);
      cv::circle(over, corners.front(), 12, cv::Scalar(0, 0, 255), 2);
      if (!cv::imwrite(a.overlay, over)) throw std::runtime_error(a.overlay + ": cannot write");
    }
  }
  save_calibration(cal, a.out);
  std::cout << "wrote " << a.out << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::cerr << "coop-calibrate: " << e.what() << "\n";
    return 1;
  }
}
