// The robots' eyes: occlusion by the box, the goal in the half of the image geometry predicts,
// and the dark frame of a lens pressed against the box.
#include <gtest/gtest.h>

#include "coop/sim/geometry.hpp"
#include "coop/sim/render/eye_lens.hpp"
#include "render_fixture.hpp"

namespace coop::sim::render::test {
namespace {

int count(const cv::Mat& mask) {
  return cv::countNonZero(mask);
}

// The Observer's thresholds (scenarios/lab.yaml), which the goal must not pass behind the box.
cv::Mat goal_green(const cv::Mat& bgr) {
  return hsv_mask(bgr, 45, 85, 120, 70);
}
cv::Mat marker_red(const cv::Mat& bgr) {
  return hsv_mask(bgr, 170, 10, 120, 70);
}

// Robot 0 behind the box (away from the goal), facing it, `gap_m` from the lens to the box face.
WorldSnapshot behind_box(const Scenario& sc, double gap_m, double along_m) {
  WorldSnapshot s = snapshot_of(sc);
  const double face_y = sc.box.pose.y - 0.5 * sc.box.width_m;
  s.robots[0].pose =
      Pose2{sc.box.pose.x + along_m, face_y - gap_m - sc.robot_model.body_radius_m, deg(90)};
  s.robots[1].pose = Pose2{0.3, 0.3, 0.0};
  return s;
}

// The framed source (its edge copied onto a one-pixel frame) gives the border-replicated
// remap's image exactly, corners (rays beyond the source) included.
TEST(Eye, FramedSourceGivesTheSameImage) {
  const Scenario sc = arena1();
  for (double hfov : {131.0, 94.0}) {
    EyeCameraConfig eye = sc.eye;
    eye.lens = EyeLens::kEquisolid;
    eye.hfov_rad = deg(hfov);
    const EyeLensMap map(eye);
    const cv::Size size = map.source_size();
    cv::Mat source(size, CV_8UC4), framed(size.height + 2, size.width + 2, CV_8UC4);
    cv::randu(source, 0, 256);
    source.copyTo(framed(cv::Rect(1, 1, size.width, size.height)));
    EyeLensMap::replicate_edge(framed);
    cv::Mat a, b;
    map.apply(source, a);
    map.apply_framed(framed, b);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << hfov;
  }
}

// The image corners beyond the source take the source's edge pixel that source_point names
// (the projected eye counts a marker's smear there from it): a source that changes along one
// axis only shows it exactly.
TEST(Eye, CornersTakeTheEdgePixelSourcePointNames) {
  const Scenario sc = arena1();
  EyeCameraConfig eye = sc.eye;
  eye.lens = EyeLens::kEquisolid;
  eye.hfov_rad = deg(131);
  const EyeLensMap map(eye);
  const cv::Size size = map.source_size();
  for (int axis = 0; axis < 2; ++axis) {
    cv::Mat line(axis == 0 ? cv::Size(size.width, 1) : cv::Size(1, size.height), CV_8UC4);
    cv::randu(line, 0, 256);
    cv::Mat source;
    cv::repeat(line, axis == 0 ? size.height : 1, axis == 0 ? 1 : size.width, source);
    cv::Mat image;
    map.apply(source, image);
    const int n = axis == 0 ? size.width : size.height;
    int corners = 0;
    for (int v = 0; v < image.rows; ++v) {
      for (int u = 0; u < image.cols; ++u) {
        const cv::Point2d p = map.source_point(u, v);
        const double c = axis == 0 ? p.x : p.y;
        if (c >= -0.5 && c <= n - 0.5) continue;
        ++corners;
        const int edge = c < 0 ? 0 : n - 1;
        const cv::Vec4b want =
            axis == 0 ? line.at<cv::Vec4b>(0, edge) : line.at<cv::Vec4b>(edge, 0);
        ASSERT_EQ(image.at<cv::Vec4b>(v, u), want) << u << "," << v;
      }
    }
    EXPECT_GT(corners, 100) << axis;
  }
}

TEST(Eye, FrameShape) {
  const Scenario sc = arena1();
  SceneRenderer r(context(), sc);
  WorldSnapshot s = behind_box(sc, 0.3, 0.0);
  s.time_s = 1.25;
  const ImageRgb a = r.render_eye(s, 0);
  EXPECT_EQ(a.width_px, 192);
  EXPECT_EQ(a.height_px, 144);
  EXPECT_EQ(a.rgb.size(), 192u * 144u * 3u);
  EXPECT_EQ(a.stamp_s, 1.25);
  const ImageRgb b = r.render_eye(s, 0);
  EXPECT_EQ(b.seq, a.seq + 1);
  EXPECT_EQ(a.rgb, b.rgb);  // deterministic
}

TEST(Eye, BoxHidesTheGoalFromADockedRobot) {
  const Scenario sc = arena1();  // goal 2.3 m beyond the box, straight ahead
  SceneRenderer r(context(), sc);
  for (double gap : {0.015, 0.05, 0.15}) {
    for (double along : {-0.28, 0.0, 0.28}) {
      SCOPED_TRACE("gap " + std::to_string(gap) + " along " + std::to_string(along));
      const WorldSnapshot s = behind_box(sc, gap, along);
      ASSERT_FALSE(r.eye_blocked(s, 0));
      const cv::Mat bgr = eye_bgr(r.render_eye(s, 0));
      EXPECT_EQ(count(goal_green(bgr)), 0);
      // It does see something: the cardboard fills most of the view.
      cv::Scalar mean = cv::mean(bgr);
      EXPECT_GT(mean[0] + mean[1] + mean[2], 100.0);
    }
  }
  // The same robot with the box taken out of the way sees the goal (the test can fail).
  WorldSnapshot clear = behind_box(sc, 0.05, 0.0);
  clear.box.pose.x = 0.6;
  clear.box.pose.y = 2.9;
  EXPECT_GT(count(goal_green(eye_bgr(r.render_eye(clear, 0)))), 15);  // ~7 × 5 px at 2.4 m
}

TEST(Eye, GoalAppearsInTheHalfGeometrySays) {
  const Scenario sc = arena1();
  SceneRenderer r(context(), sc);
  for (double heading_deg : {60.0, 75.0, 90.0, 105.0, 120.0}) {
    SCOPED_TRACE("heading " + std::to_string(heading_deg));
    WorldSnapshot s = snapshot_of(sc);
    s.box.pose = Pose2{0.5, 2.5, 0.0};                      // out of the line of sight
    s.robots[0].pose = Pose2{1.70, 1.2, deg(heading_deg)};  // never dead ahead
    s.robots[1].pose = Pose2{3.3, 0.3, 0.0};
    const CameraModel cam = r.eye_model(s, 0);
    const Vec3 goal = goal_top_centre(sc.goal, s.goal);
    const cv::Point2d expected = cam.project(Vec3{goal.x, goal.y, 0.5 * goal.z});
    const std::vector<Blob> found = blobs(goal_green(eye_bgr(r.render_eye(s, 0))), 4.0);
    ASSERT_FALSE(found.empty());
    const bool left_expected = expected.x < 95.5;
    EXPECT_EQ(found[0].centre.x < 95.5, left_expected);
    EXPECT_NEAR(found[0].centre.x, expected.x, 3.0);
  }
}

TEST(Eye, SeesTheRedPatchesWhenApproaching) {
  const Scenario sc = arena1();  // patches on the top and on the long sides
  SceneRenderer r(context(), sc);
  const WorldSnapshot s = behind_box(sc, 0.25, 0.35);
  EXPECT_GT(count(marker_red(eye_bgr(r.render_eye(s, 0)))), 100);
}

TEST(Eye, DarkWhenPressedAgainstTheBox) {
  const Scenario sc = arena1();
  SceneRenderer r(context(), sc);
  const WorldSnapshot pressed = behind_box(sc, 0.004, 0.1);
  ASSERT_TRUE(r.eye_blocked(pressed, 0));
  const ImageRgb dark = r.render_eye(pressed, 0);
  for (std::size_t i = 0; i < dark.rgb.size(); ++i) ASSERT_LT(dark.rgb[i], 16) << i;
  // Just beyond the near plane the view is the lit cardboard again.
  const WorldSnapshot close = behind_box(sc, 0.02, 0.1);
  EXPECT_FALSE(r.eye_blocked(close, 0));
  const cv::Scalar mean = cv::mean(eye_bgr(r.render_eye(close, 0)));
  EXPECT_GT(mean[0] + mean[1] + mean[2], 100.0);
}

TEST(Eye, BlockedByARobotAWallTheGoalAndACube) {
  Scenario sc = arena1();
  SceneRenderer r(context(), sc);
  WorldSnapshot s = snapshot_of(sc);
  s.box.pose = Pose2{0.6, 2.6, 0.0};
  // Nose to nose with robot 1.
  s.robots[0].pose = Pose2{1.0, 1.0, 0.0};
  s.robots[1].pose = Pose2{1.0 + 2 * sc.robot_model.body_radius_m + 0.005, 1.0, 0.0};
  EXPECT_TRUE(r.eye_blocked(s, 0));
  // Facing the wall at x = 0.
  s.robots[1].pose = Pose2{2.5, 1.0, 0.0};
  s.robots[0].pose = Pose2{sc.robot_model.body_radius_m + 0.005, 1.5, deg(180)};
  EXPECT_TRUE(r.eye_blocked(s, 0));
  // Against the goal's side.
  s.robots[0].pose = Pose2{s.goal.x, s.goal.y - 0.5 * sc.goal.size_y_m - 0.0754, deg(90)};
  EXPECT_TRUE(r.eye_blocked(s, 0));
  // In the open.
  s.robots[0].pose = Pose2{1.8, 1.5, 0.0};
  EXPECT_FALSE(r.eye_blocked(s, 0));
  // Against a red cube standing at the box's end.
  sc.box.markers.kind = MarkerKind::kCube;
  SceneRenderer cubes(context(), sc);
  const double tip = s.box.pose.x + 0.5 * sc.box.length_m + sc.box.markers.size_m;
  s.robots[0].pose = Pose2{tip + sc.robot_model.body_radius_m + 0.004, s.box.pose.y, deg(180)};
  EXPECT_TRUE(cubes.eye_blocked(s, 0));
  EXPECT_FALSE(r.eye_blocked(s, 0));  // without the cubes the box end is 11 cm away
}

}  // namespace
}  // namespace coop::sim::render::test

namespace coop::sim::render::test {
namespace {

// The Khepera IV's wide-angle lens (131° across, equisolid): the goal 55° off the heading, which
// a 94° pinhole cannot see, lands where r = 2f·sin(θ/2) puts it.
TEST(Eye, WideLensSeesWhatThePinholeCannotWhereTheLensSays) {
  Scenario sc = arena1();
  WorldSnapshot s = snapshot_of(sc);
  s.box.pose = Pose2{0.5, 2.5, 0.0};  // out of the line of sight
  s.robots[1].pose = Pose2{3.3, 0.3, 0.0};
  const double bearing = std::atan2(s.goal.y - 1.2, s.goal.x - 1.70);
  for (double off_deg : {-55.0, 55.0, 20.0}) {
    SCOPED_TRACE("goal " + std::to_string(off_deg) + " deg off the heading");
    s.robots[0].pose = Pose2{1.70, 1.2, bearing - deg(off_deg)};
    sc.eye.lens = EyeLens::kPinhole;
    sc.eye.hfov_rad = deg(94.0);
    SceneRenderer pinhole(context(), sc);
    const int seen_pinhole = count(goal_green(eye_bgr(pinhole.render_eye(s, 0))));
    EXPECT_EQ(seen_pinhole > 0, std::abs(off_deg) < 40.0);

    sc.eye.lens = EyeLens::kEquisolid;
    sc.eye.hfov_rad = deg(131.0);
    SceneRenderer wide(context(), sc);
    const EyeLensMap lens(sc.eye);
    EXPECT_NEAR(lens.focal_px(), 88.7, 0.5);  // the sensor's focal length at the centre
    const CameraModel cam = wide.eye_model(s, 0);
    const Vec3 goal = goal_top_centre(sc.goal, s.goal);
    const cv::Point2d expected = lens.project(cam.to_camera(Vec3{goal.x, goal.y, 0.5 * goal.z}));
    const std::vector<Blob> found = blobs(goal_green(eye_bgr(wide.render_eye(s, 0))), 4.0);
    ASSERT_FALSE(found.empty());
    EXPECT_NEAR(found[0].centre.x, expected.x, 3.0);
    EXPECT_NEAR(found[0].centre.y, expected.y, 3.0);
  }
}

}  // namespace
}  // namespace coop::sim::render::test
