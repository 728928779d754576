// The overhead camera against an independent model: blob centroids in the rendered frame must
// lie within 1 px of cv::projectPoints of the true 3-D centres (marker_centres and
// goal_top_centre from coop::world's geometry), with the same intrinsics and distortion.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "coop/sim/geometry.hpp"
#include "render_fixture.hpp"

namespace coop::sim::render::test {
namespace {

struct Placement {
  Pose2 box, goal;
};

struct Case {
  std::string name;
  Scenario scenario;
  std::vector<Placement> placements;
};

cv::Point2d project(const CameraModel& cam, const Vec3& p) {
  std::vector<cv::Point3d> world{{p.x, p.y, p.z}};
  std::vector<cv::Point2d> image;
  cv::projectPoints(world, cam.rvec, cam.tvec, cam.K, cam.dist, image);
  return image[0];
}

// Whether the segment from the camera to p passes through the box (slab test in the box frame).
bool box_hides(const BoxConfig& box, const Pose2& pose, const Vec3& camera, const Vec3& p) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  auto local = [&](const Vec3& w) {
    const double dx = w.x - pose.x, dy = w.y - pose.y;
    return cv::Vec3d(c * dx + s * dy, -s * dx + c * dy, w.z);
  };
  const cv::Vec3d a = local(camera), d = local(p) - a;
  const cv::Vec3d lo(-0.5 * box.length_m, -0.5 * box.width_m, 0.0);
  const cv::Vec3d hi(0.5 * box.length_m, 0.5 * box.width_m, box.height_m);
  double t0 = 0.0, t1 = 1.0 - 1e-9;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// A cube's top face is whole in view when none of its corners (1 mm inside) is behind the box,
// which is taller than the cube and stands right against it.
bool cube_top_visible(const BoxConfig& box, const Pose2& pose, const Vec3& camera, int end) {
  const double s = box.markers.size_m, h = 0.5 * s - 0.001;
  const double along = (end == 0 ? 1.0 : -1.0) * (0.5 * box.length_m + 0.5 * s);
  for (double dx : {-h, h}) {
    for (double dy : {-h, h}) {
      const Vec2 q = to_world(pose, along + dx, dy);
      if (box_hides(box, pose, camera, Vec3{q.x, q.y, s})) return false;
    }
  }
  return true;
}

double nearest(const std::vector<Blob>& found, cv::Point2d p) {
  double best = 1e9;
  for (const Blob& b : found) best = std::min(best, cv::norm(b.centre - p));
  return best;
}

// Top-only patches: seen obliquely, a side patch touches the top patch along the box's edge and
// the two merge into one blob whose centroid is no longer the top patch's centre. The Observer's
// own marker model (marker_centres) is the top patch's centre for the same reason.
Scenario top_patches(Scenario sc) {
  sc.box.markers.kind = MarkerKind::kPatch;
  sc.box.markers.on_top = true;
  sc.box.markers.on_sides = false;
  sc.overhead.noise_sd = 0.0;
  sc.robots.clear();
  return sc;
}

Scenario with_lens(Scenario sc, Distortion d) {
  sc.overhead.intrinsics.distortion = d;
  return sc;
}

const Distortion kNoLens{};
const Distortion kLabLens{0.05, -0.02, 0.0, 0.0, 0.0};       // scenarios/lab.yaml
const Distortion kBarrel{-0.28, 0.09, 0.001, -0.0015, 0.0};  // a strong wide-angle webcam lens

std::vector<Placement> arena1_placements() {
  return {{{1.829, 0.60, 0.0}, {1.829, 2.90, 0.0}},
          {{3.00, 0.45, deg(30)}, {0.70, 2.70, deg(10)}},
          {{1.20, 2.00, deg(-45)}, {3.10, 0.60, 0.0}},
          {{0.70, 0.90, deg(100)}, {3.10, 2.90, deg(45)}},
          {{2.60, 2.70, deg(60)}, {0.50, 1.50, 0.0}}};
}

std::vector<Placement> arena2_placements() {
  return {{{1.00, 1.219, deg(90)}, {6.20, 1.219, 0.0}},
          {{3.00, 0.80, deg(70)}, {5.80, 0.50, 0.0}},
          {{5.20, 1.50, deg(110)}, {2.00, 0.40, deg(20)}},
          {{2.20, 1.80, deg(90)}, {6.30, 2.00, 0.0}}};
}

std::vector<Case> cases() {
  std::vector<Case> out;
  const std::pair<const char*, Distortion> lenses[] = {
      {"pinhole", kNoLens}, {"lab_lens", kLabLens}, {"barrel", kBarrel}};
  for (const auto& [lens_name, lens] : lenses) {
    out.push_back({std::string("arena1_patches_") + lens_name,
                   with_lens(top_patches(arena1()), lens), arena1_placements()});
    out.push_back({std::string("arena2_patches_") + lens_name,
                   with_lens(top_patches(arena2()), lens), arena2_placements()});
    Scenario cubes = with_lens(top_patches(arena2()), lens);
    cubes.box.markers.kind = MarkerKind::kCube;
    std::vector<Placement> cube_placements = arena2_placements();
    // Box pointing at the camera: the near cube's top is whole in view.
    cube_placements.push_back({{2.50, 1.00, deg(10)}, {6.20, 1.80, 0.0}});
    cube_placements.push_back({{4.00, 1.60, deg(-160)}, {1.50, 0.50, 0.0}});
    cube_placements.push_back({{1.50, 1.40, deg(-20)}, {5.90, 0.60, 0.0}});
    out.push_back({std::string("arena2_cubes_") + lens_name, cubes, cube_placements});
  }
  return out;
}

class OverheadAccuracy : public ::testing::TestWithParam<Case> {};

TEST_P(OverheadAccuracy, CentroidsWithinOnePixelOfProjectPoints) {
  const Case& c = GetParam();
  SceneRenderer renderer(context(), c.scenario);
  const CameraModel& cam = renderer.overhead_model();
  int checked = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < c.placements.size(); ++i) {
    SCOPED_TRACE("placement " + std::to_string(i));
    WorldSnapshot snap;
    snap.box.pose = c.placements[i].box;
    snap.goal = c.placements[i].goal;
    const cv::Mat frame = renderer.render_overhead(snap);
    ASSERT_EQ(frame.type(), CV_8UC3);
    ASSERT_EQ(frame.cols, 1920);
    ASSERT_EQ(frame.rows, 1080);
    // Top faces are lit to their own colour, side faces at most ~70 % of it: a value threshold
    // halfway keeps only the top faces the 3-D centres refer to.
    const std::vector<Blob> red = blobs(hsv_mask(frame, 170, 10, 120, 165), 20.0);
    const std::vector<Blob> green = blobs(hsv_mask(frame, 45, 85, 120, 185), 20.0);
    ASSERT_EQ(red.size(), 2u);
    ASSERT_EQ(green.size(), 1u);
    const auto markers = marker_centres(c.scenario.box, snap.box.pose);
    for (int end = 0; end < 2; ++end) {
      // A cube top partly behind the taller box has a shifted centroid: nothing to compare.
      if (c.scenario.box.markers.kind == MarkerKind::kCube &&
          !cube_top_visible(c.scenario.box, snap.box.pose, c.scenario.overhead.position, end))
        continue;
      const cv::Point2d expected = project(cam, markers[end]);
      const double error = nearest(red, expected);
      worst = std::max(worst, error);
      EXPECT_LT(error, 1.0) << "marker expected at " << expected;
      ++checked;
    }
    const cv::Point2d goal = project(cam, goal_top_centre(c.scenario.goal, snap.goal));
    worst = std::max(worst, nearest(green, goal));
    EXPECT_LT(nearest(green, goal), 1.0) << "goal expected at " << goal;
  }
  EXPECT_GE(checked, 3);
  RecordProperty("worst_error_px", std::to_string(worst));
  std::printf("%s: %d markers, worst centroid error %.3f px\n", c.name.c_str(), checked, worst);
}

INSTANTIATE_TEST_SUITE_P(BothArenas, OverheadAccuracy, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

// The CameraModel helper agrees with cv::projectPoints and with its own pinhole part.
TEST(CameraModel, ProjectMatchesProjectPoints) {
  Scenario sc = arena1();
  sc.overhead.intrinsics.distortion = kBarrel;
  const CameraModel cam = overhead_camera_model(sc.overhead);
  const Vec3 p{2.0, 1.5, 0.1};
  EXPECT_LT(cv::norm(cam.project(p) - project(cam, p)), 1e-9);
  sc.overhead.intrinsics.distortion = kNoLens;
  const CameraModel pin = overhead_camera_model(sc.overhead);
  EXPECT_LT(cv::norm(pin.project(p) - pin.project_pinhole(p)), 1e-9);
  // The look-at point projects to the principal point.
  const cv::Point2d centre = pin.project(sc.overhead.look_at);
  EXPECT_NEAR(centre.x, 959.5, 1e-9);
  EXPECT_NEAR(centre.y, 539.5, 1e-9);
}

TEST(CameraModel, WorldUpIsImageUp) {
  const CameraModel cam = overhead_camera_model(arena1().overhead);
  const cv::Point2d low = cam.project(Vec3{1.5, 1.5, 0.0});
  const cv::Point2d high = cam.project(Vec3{1.5, 1.5, 0.5});
  EXPECT_LT(high.y, low.y);  // higher in the world → nearer the top of the image
  // The rotation is orthonormal and right-handed.
  const cv::Matx33d should_be_eye = cam.R * cam.R.t();
  EXPECT_LT(cv::norm(should_be_eye - cv::Matx33d::eye()), 1e-12);
  EXPECT_NEAR(cv::determinant(cam.R), 1.0, 1e-12);
}

TEST(CameraModel, ExplicitIntrinsicsAreKept) {
  OverheadCameraConfig c = arena1().overhead;
  c.intrinsics.fx_px = 1400.0;
  c.intrinsics.fy_px = 1390.0;
  c.intrinsics.cx_px = 950.0;
  c.intrinsics.cy_px = 530.0;
  const CameraModel cam = overhead_camera_model(c);
  EXPECT_EQ(cam.K(0, 0), 1400.0);
  EXPECT_EQ(cam.K(1, 1), 1390.0);
  EXPECT_EQ(cam.K(0, 2), 950.0);
  EXPECT_EQ(cam.K(1, 2), 530.0);
}

// Under barrel distortion the renderer draws a wider pinhole view so the frame has no holes.
TEST(OverheadFrame, PinholeViewCoversTheDistortedFrame) {
  Scenario sc = with_lens(arena1(), kBarrel);
  SceneRenderer renderer(context(), sc);
  const PinholeView view = renderer.overhead_pinhole_view();
  // Barrel distortion pulls the corners in: the undistorted view must be larger than the frame.
  EXPECT_GT(view.size.width, 1920);
  EXPECT_GT(view.size.height, 1080);
  const cv::Mat frame = renderer.render_overhead(snapshot_of(sc));
  // No black borders: every corner pixel shows the room.
  for (cv::Point p :
       {cv::Point(0, 0), cv::Point(1919, 0), cv::Point(0, 1079), cv::Point(1919, 1079)}) {
    const cv::Vec3b px = frame.at<cv::Vec3b>(p);
    EXPECT_GT(px[0] + px[1] + px[2], 60) << p;
  }
}

}  // namespace
}  // namespace coop::sim::render::test
