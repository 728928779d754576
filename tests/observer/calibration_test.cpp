// Checkerboard calibration on real photos (Debian's opencv-doc) and the floor mapper against an
// analytic camera with known K, distortion and pose.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "camera_fixture.hpp"
#include "coop/observer/calibration.hpp"
#include "coop/observer/floor_mapper.hpp"
#include "coop/platform/math.hpp"
#include "temp_dir.hpp"

namespace coop::observer {
namespace {

namespace fs = std::filesystem;
using testing::look_at_camera;
using testing::project;

const char* kDocData = "/usr/share/doc/opencv-doc/examples/data";

std::vector<fs::path> opencv_doc_left_images() {
  std::vector<fs::path> out;
  if (!fs::is_directory(kDocData)) return out;
  for (const auto& e : fs::directory_iterator(kDocData)) {
    const std::string name = e.path().filename().string();
    // left01.jpg … left14.jpg (left.jpg is another scene)
    if (name.size() == 10 && name.rfind("left", 0) == 0 && e.path().extension() == ".jpg")
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Calibration, RealPhotosFromOpencvDocGiveSubPixelRms) {
  const std::vector<fs::path> files = opencv_doc_left_images();
  if (files.empty())
    GTEST_SKIP() << "opencv-doc is not installed (tools/install-deps.sh installs it)";
  const cv::Size pattern(9, 6);
  std::vector<std::vector<cv::Point2f>> views;
  cv::Size size;
  for (const fs::path& f : files) {
    const cv::Mat img = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(img.empty()) << f;
    size = img.size();
    std::vector<cv::Point2f> corners = find_chessboard(img, pattern);
    if (!corners.empty()) views.push_back(std::move(corners));
  }
  EXPECT_GE(views.size(), files.size() - 2) << "the board should be found in almost every photo";
  const CameraCalibration cal = calibrate_intrinsics(views, size, ChessboardSpec{pattern, 0.025});
  std::cout << "opencv-doc left*.jpg: " << views.size() << "/" << files.size()
            << " views, RMS reprojection error " << cal.rms_px << " px, fx "
            << cal.camera_matrix(0, 0) << " px\n";
  RecordProperty("rms_px", std::to_string(cal.rms_px));
  EXPECT_LT(cal.rms_px, 1.0);
  EXPECT_GT(cal.camera_matrix(0, 0), 300.0);  // a 640×480 webcam: f ≈ 530 px
  EXPECT_LT(cal.camera_matrix(0, 0), 800.0);
  EXPECT_NEAR(cal.camera_matrix(0, 2), size.width / 2.0, size.width * 0.1);
}

TEST(Calibration, NoBoardInABlankImage) {
  const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(128));
  EXPECT_TRUE(find_chessboard(blank, {9, 6}).empty());
  EXPECT_THROW(calibrate_intrinsics({}, {640, 480}, ChessboardSpec{}), std::runtime_error);
}

// Arena 1 (3.658 × 3.353 m), camera 2.90 m up near one edge: the thesis's set-up.
CameraCalibration arena1_camera() {
  return look_at_camera({1.83, -0.60, 2.90}, {1.83, 1.5, 0.0});
}

TEST(FloorMapper, AnalyticCameraRoundTripAcrossArena1) {
  const CameraCalibration cal = arena1_camera();
  const FloorMapper mapper(cal);
  EXPECT_NEAR(mapper.camera_position().z, 2.90, 1e-9);
  double worst = 0.0;
  for (double x = 0.0; x <= 3.658; x += 0.25) {
    for (double y = 0.0; y <= 3.353; y += 0.25) {
      const cv::Point2d px = mapper.floor_to_pixel(cv::Point2d(x, y));
      const std::optional<cv::Point2d> back = mapper.pixel_to_floor(px);
      ASSERT_TRUE(back.has_value());
      worst = std::max(worst, cv::norm(*back - cv::Point2d(x, y)));
    }
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(FloorMapper, RaisedPlanesAndRaysAboveTheHorizon) {
  const FloorMapper mapper(arena1_camera());
  // A marker on the box top, 0.183 m up: mapped to that plane it comes back exactly; mapped to
  // the floor it lands further from the camera (parallax).
  const cv::Point3d top(1.2, 2.4, 0.183);
  const cv::Point2d px = mapper.floor_to_pixel(top);
  const auto on_top = mapper.pixel_to_floor(px, 0.183);
  ASSERT_TRUE(on_top);
  EXPECT_LT(cv::norm(*on_top - cv::Point2d(1.2, 2.4)), 1e-6);
  const auto on_floor = mapper.pixel_to_floor(px, 0.0);
  ASSERT_TRUE(on_floor);
  EXPECT_GT(on_floor->y, 2.4 + 0.05);
  // The top row of a camera tilted down ~45° sees the floor; a ray pointing up does not.
  const CameraCalibration level = look_at_camera({1.8, 0.0, 1.0}, {1.8, 5.0, 1.0});
  EXPECT_FALSE(FloorMapper(level).pixel_to_floor({960, 10}).has_value());
  CameraCalibration none = arena1_camera();
  none.has_floor = false;
  EXPECT_THROW(FloorMapper{none}, std::invalid_argument);
}

TEST(FloorBoard, CornersFollowOriginYawAndOrder) {
  FloorBoard fb{ChessboardSpec{{4, 3}, 0.1}, {1.0, 2.0}, coop::kPi / 2, false};
  std::vector<cv::Point3f> p = floor_board_points(fb);
  ASSERT_EQ(p.size(), 12u);
  EXPECT_NEAR(p[0].x, 1.0, 1e-6);
  EXPECT_NEAR(p[0].y, 2.0, 1e-6);
  EXPECT_NEAR(p[1].x, 1.0, 1e-6);  // rows run along +y when yaw is 90°
  EXPECT_NEAR(p[1].y, 2.1, 1e-6);
  EXPECT_NEAR(p[4].x, 0.9, 1e-6);  // the next row is at −x
  fb.column_sign = -1;             // rows still along +y, the next row now at +x
  p = floor_board_points(fb);
  EXPECT_NEAR(p[4].x, 1.1, 1e-6);
  EXPECT_NEAR(p[1].y, 2.1, 1e-6);
  fb.column_sign = 0;
  fb.reversed = true;
  p = floor_board_points(fb);
  EXPECT_NEAR(p[11].y, 2.0, 1e-6);
  EXPECT_NEAR(p[11].x, 1.0, 1e-6);
}

TEST(FloorBoard, ColumnDirectionFollowsFromTheCameraBeingAbove) {
  const CameraCalibration truth = arena1_camera();
  for (int sign : {1, -1}) {
    FloorBoard fb{ChessboardSpec{{9, 6}, 0.08}, {1.2, 1.6}, 0.4, false, sign};
    const std::vector<cv::Point2f> px = project(truth, floor_board_points(fb));
    CameraCalibration cal = truth;
    cal.has_floor = false;
    fb.column_sign = 0;
    EXPECT_EQ(solve_floor_pose(cal, px, fb), sign);
    EXPECT_LT(cal.floor_rms_px, 1e-3);
    EXPECT_NEAR(FloorMapper(cal).camera_position().z, 2.90, 1e-4);
    fb.column_sign = -sign;  // the wrong one, forced
    EXPECT_THROW(solve_floor_pose(cal, px, fb), std::runtime_error);
  }
}

// The whole chain on analytic corners: several board views with 0.1 px corner noise →
// calibrateCamera → one floor board → solvePnP → floor points across the arena.
struct ChainResult {
  double worst_m = 0.0;
  double rms_px = 0.0;
  std::size_t checked = 0;  ///< check points in view
};

ChainResult calibrate_from_projected_views(const CameraCalibration& truth, const FloorBoard& floor,
                                           const std::vector<cv::Point2d>& check_points) {
  cv::RNG rng(5);
  const ChessboardSpec spec{{9, 6}, 0.08};
  std::vector<std::vector<cv::Point2f>> views;
  // Boards held at various tilts, spread over the whole image (as a careful calibration does:
  // distortion is only known where boards were seen).
  const cv::Matx33d k_inv = truth.camera_matrix.inv();
  for (int v = 0; v < 15; ++v) {
    const cv::Vec3d rvec(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 0.3));
    const double depth = rng.uniform(1.2, 2.2);
    const cv::Vec3d aim = k_inv * cv::Vec3d((v % 5 + 0.5) / 5.0 * truth.image_size.width,
                                            (v / 5 + 0.5) / 3.0 * truth.image_size.height, 1.0);
    const cv::Vec3d tvec = depth * aim - cv::Vec3d(0.32, 0.2, 0.0);  // board centre on the aim
    std::vector<cv::Point2f> px;
    cv::projectPoints(chessboard_points(spec), rvec, tvec, truth.camera_matrix, truth.distortion,
                      px);
    for (auto& p : px)
      p +=
          cv::Point2f(static_cast<float>(rng.gaussian(0.1)), static_cast<float>(rng.gaussian(0.1)));
    views.push_back(px);
  }
  CameraCalibration cal = calibrate_intrinsics(views, truth.image_size, spec);
  std::vector<cv::Point2f> floor_px = project(truth, floor_board_points(floor));
  for (auto& p : floor_px)
    p += cv::Point2f(static_cast<float>(rng.gaussian(0.1)), static_cast<float>(rng.gaussian(0.1)));
  solve_floor_pose(cal, floor_px, floor);
  const FloorMapper truth_map(truth), mapper(cal);
  ChainResult r;
  r.rms_px = cal.rms_px;
  const cv::Rect inside(20, 20, truth.image_size.width - 40, truth.image_size.height - 40);
  for (const cv::Point2d& p : check_points) {
    const cv::Point2d px = truth_map.floor_to_pixel(p);
    if (!inside.contains(px)) continue;  // not in view: nothing to map
    ++r.checked;
    const auto back = mapper.pixel_to_floor(px);
    if (!back) return ChainResult{1e9, cal.rms_px, r.checked};
    r.worst_m = std::max(r.worst_m, cv::norm(*back - p));
  }
  return r;
}

TEST(Calibration, AnalyticChainMapsArena1Within10mm) {
  std::vector<cv::Point2d> pts;
  for (double x = 0.1; x <= 3.6; x += 0.35)
    for (double y = 0.1; y <= 3.3; y += 0.35) pts.emplace_back(x, y);
  const FloorBoard floor{ChessboardSpec{{9, 6}, 0.08}, {1.5, 1.4}, 0.0, false};
  const ChainResult r = calibrate_from_projected_views(arena1_camera(), floor, pts);
  std::cout << "analytic Arena 1: worst floor error " << r.worst_m * 1000 << " mm over "
            << r.checked << "/" << pts.size() << " points in view (calibration RMS " << r.rms_px
            << " px)\n";
  EXPECT_GT(r.checked, pts.size() * 3 / 4);
  EXPECT_LT(r.worst_m, 0.010);
}

TEST(Calibration, AnalyticChainMapsArena2FarEndWithin30mm) {
  // Arena 2 (6.706 × 2.438 m), camera at one end: the far end is strongly foreshortened.
  const CameraCalibration truth = look_at_camera({1.22, -0.3, 2.9}, {1.22, 3.5, 0.0});
  std::vector<cv::Point2d> far_end;
  for (double x = 0.2; x <= 2.3; x += 0.3)
    for (double y = 5.5; y <= 6.6; y += 0.3) far_end.emplace_back(x, y);
  const FloorBoard floor{ChessboardSpec{{9, 6}, 0.08}, {0.9, 2.5}, 0.0, false};
  const ChainResult r = calibrate_from_projected_views(truth, floor, far_end);
  std::cout << "analytic Arena 2 far end: worst floor error " << r.worst_m * 1000 << " mm over "
            << r.checked << "/" << far_end.size() << " points in view\n";
  EXPECT_EQ(r.checked, far_end.size());
  EXPECT_LT(r.worst_m, 0.030);
}

TEST(Calibration, SavesAndLoadsYamlAndJson) {
  CameraCalibration cal = arena1_camera();
  cal.rms_px = 0.31;
  cal.views = 12;
  cal.floor_rms_px = 0.05;
  const coop::test_support::TempDir dir;
  for (const char* ext : {".yaml", ".json"}) {
    const fs::path path = dir / ("calibration" + std::string(ext));
    save_calibration(cal, path.string());
    const CameraCalibration back = load_calibration(path.string());
    EXPECT_EQ(back.image_size, cal.image_size);
    for (int i = 0; i < 9; ++i)
      EXPECT_DOUBLE_EQ(back.camera_matrix.val[i], cal.camera_matrix.val[i]);
    for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(back.distortion[i], cal.distortion[i]);
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(back.rvec[i], cal.rvec[i]);
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(back.tvec[i], cal.tvec[i]);
    EXPECT_TRUE(back.has_floor);
    EXPECT_DOUBLE_EQ(back.rms_px, 0.31);
    EXPECT_EQ(back.views, 12);
  }
}

TEST(Calibration, LoadErrorsNameTheFileAndKey) {
  const coop::test_support::TempDir dir;
  const fs::path path = dir / "bad.yaml";
  {
    std::ofstream out(path);
    out << "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n";
  }
  try {
    load_calibration(path.string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("camera_matrix"), std::string::npos) << what;
  }
  EXPECT_THROW(load_calibration("/nonexistent/calib.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace coop::observer
