// The Observer on the simulator's rendered frames: calibration from boards rendered on the floor
// against the renderer's true camera, and detections against the projection of the true marker
// and goal positions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "coop/observer/calibration.hpp"
#include "coop/observer/detector.hpp"
#include "coop/observer/floor_mapper.hpp"
#include "coop/sim/geometry.hpp"
#include "coop/sim/render/scene_renderer.hpp"
#include "coop/sim/scenario_loader.hpp"

namespace coop::observer {
namespace {

using sim::render::Checkerboard;
using sim::render::OverheadOptions;
using sim::render::RenderContext;
using sim::render::SceneRenderer;

// One context per process, never destroyed: OSMesa keeps internal allocations until exit.
RenderContext& context() {
  static RenderContext* ctx = new RenderContext;
  return *ctx;
}

sim::WorldSnapshot empty_floor(const sim::Scenario& sc) {
  sim::WorldSnapshot s;
  s.box.pose = sc.box.pose;
  s.goal = sc.goal.pose;
  return s;
}

OverheadOptions boards_only() {
  OverheadOptions o;
  o.draw_box = false;
  o.draw_robots = false;
  return o;
}

// The true inner corners of a rendered board (floor frame), row-major from the board's −x, −y
// corner in its own frame.
std::vector<cv::Point3d> true_corners(const Checkerboard& b) {
  std::vector<cv::Point3d> out;
  const double c = std::cos(b.pose.theta), s = std::sin(b.pose.theta);
  for (int j = 1; j < b.squares_y; ++j)
    for (int i = 1; i < b.squares_x; ++i) {
      const double x = (i - 0.5 * b.squares_x) * b.square_m,
                   y = (j - 0.5 * b.squares_y) * b.square_m;
      out.emplace_back(b.pose.x + c * x - s * y, b.pose.y + s * x + c * y, 0.0);
    }
  return out;
}

cv::Size inner(const Checkerboard& b) {
  return {b.squares_x - 1, b.squares_y - 1};
}

// Views of one large board from cameras placed around it (as if the board were moved in front
// of a fixed camera), each aimed off the board so it lands in a different part of the image.
std::vector<std::vector<cv::Point2f>> intrinsics_views(const sim::Scenario& base,
                                                       const Checkerboard& board) {
  std::vector<std::vector<cv::Point2f>> views;
  const double elevations[] = {0.85, 1.05, 1.25};
  const double azimuths[] = {-2.4, -1.3, -0.2};
  int k = 0;
  for (double el : elevations) {
    for (double az : azimuths) {
      sim::Scenario sc = base;
      const double dist = 1.5 + 0.15 * (k % 3);
      sc.overhead.position =
          sim::Vec3{board.pose.x + dist * std::cos(el) * std::cos(az),
                    board.pose.y + dist * std::cos(el) * std::sin(az), dist * std::sin(el)};
      // Aim beside the board so it falls towards an image corner or edge in turn.
      const double off = 0.35;
      sc.overhead.look_at = sim::Vec3{board.pose.x + off * std::cos(az + 1.3 * k),
                                      board.pose.y + off * std::sin(az + 1.3 * k), 0.0};
      SceneRenderer r(context(), sc, 100 + static_cast<std::uint64_t>(k));
      r.add_checkerboard(board);
      std::vector<cv::Point2f> corners =
          find_chessboard(r.render_overhead(empty_floor(sc), boards_only()), inner(board));
      if (!corners.empty()) views.push_back(std::move(corners));
      ++k;
    }
  }
  return views;
}

struct FloorFit {
  double worst_m = 0.0, rms_m = 0.0;
  std::size_t points = 0;
  double intrinsics_rms_px = 0.0;
  int views = 0;
};

// Calibrates the scenario's camera the way a user would, then maps floor points in `check`.
FloorFit calibrate_and_check(const sim::Scenario& sc, const Checkerboard& floor_board,
                             const std::vector<cv::Point2d>& check) {
  Checkerboard big;
  big.squares_x = 10;
  big.squares_y = 7;
  big.square_m = 0.07;
  big.pose = sim::Pose2{1.5, 1.5, 0.3};
  // Both arenas use the lab's webcam: its intrinsics are calibrated once.
  static const std::vector<std::vector<cv::Point2f>> views = intrinsics_views(sc, big);
  const cv::Size size(sc.overhead.intrinsics.width_px, sc.overhead.intrinsics.height_px);
  CameraCalibration cal =
      calibrate_intrinsics(views, size, ChessboardSpec{inner(big), big.square_m});

  // The floor board, seen by the scenario's own camera.
  SceneRenderer r(context(), sc, 7);
  r.add_checkerboard(floor_board);
  const std::vector<cv::Point2f> corners =
      find_chessboard(r.render_overhead(empty_floor(sc), boards_only()), inner(floor_board));
  if (corners.empty()) return FloorFit{1e9, 1e9, 0, cal.rms_px, cal.views};
  // Which true corner the detector reported first: what the user measures with a tape.
  const sim::render::CameraModel& cam = r.overhead_model();
  const std::vector<cv::Point3d> truth = true_corners(floor_board);
  auto nearest = [&](cv::Point2f px) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < truth.size(); ++i)
      if (cv::norm(cam.project({truth[i].x, truth[i].y, 0}) - cv::Point2d(px)) <
          cv::norm(cam.project({truth[best].x, truth[best].y, 0}) - cv::Point2d(px)))
        best = i;
    return truth[best];
  };
  const cv::Point3d c0 = nearest(corners[0]), c1 = nearest(corners[1]);
  FloorBoard fb{ChessboardSpec{inner(floor_board), floor_board.square_m},
                {c0.x, c0.y},
                std::atan2(c1.y - c0.y, c1.x - c0.x),
                false,
                0};
  solve_floor_pose(cal, corners, fb);

  const FloorMapper mapper(cal);
  FloorFit fit;
  fit.intrinsics_rms_px = cal.rms_px;
  fit.views = cal.views;
  double ss = 0.0;
  for (const cv::Point2d& p : check) {
    const cv::Point2d px = cam.project({p.x, p.y, 0.0});
    if (px.x < 0 || px.y < 0 || px.x > size.width - 1 || px.y > size.height - 1) continue;
    const auto back = mapper.pixel_to_floor(px);
    if (!back) return FloorFit{1e9, 1e9, fit.points, cal.rms_px, cal.views};
    const double e = cv::norm(*back - p);
    fit.worst_m = std::max(fit.worst_m, e);
    ss += e * e;
    ++fit.points;
  }
  fit.rms_m = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(fit.points, 1)));
  return fit;
}

// One test for both arenas: they share the lab webcam, whose intrinsics take most of the time.
TEST(RenderedCalibration, Arena1Within10mmAndArena2FarEndWithin30mm) {
  const sim::Scenario sc1 = sim::load_scenario("scenarios/arena1.yaml");
  Checkerboard board1;
  board1.pose = sim::Pose2{1.8, 1.8, 0.0};  // mid-arena, as a user would lay it
  std::vector<cv::Point2d> grid;
  for (double x = 0.05; x < sc1.arena.width_m; x += 0.3)
    for (double y = 0.05; y < sc1.arena.length_m; y += 0.3) grid.emplace_back(x, y);
  const FloorFit fit1 = calibrate_and_check(sc1, board1, grid);
  std::cout << "rendered Arena 1: " << fit1.views << " views, intrinsics RMS "
            << fit1.intrinsics_rms_px << " px; floor error worst " << fit1.worst_m * 1000
            << " mm, RMS " << fit1.rms_m * 1000 << " mm over " << fit1.points << " points\n";
  EXPECT_GE(fit1.views, 6);
  EXPECT_GT(fit1.points, grid.size() / 2);
  EXPECT_LT(fit1.worst_m, 0.010);

  const sim::Scenario sc2 = sim::load_scenario("scenarios/arena2.yaml");
  ASSERT_EQ(sc2.overhead.intrinsics.hfov_rad, sc1.overhead.intrinsics.hfov_rad);  // same webcam
  Checkerboard board2;
  board2.pose = sim::Pose2{2.5, 1.2, 0.0};
  std::vector<cv::Point2d> far_end;
  for (double x = 5.5; x < sc2.arena.width_m; x += 0.25)
    for (double y = 0.1; y < sc2.arena.length_m; y += 0.3) far_end.emplace_back(x, y);
  const FloorFit fit2 = calibrate_and_check(sc2, board2, far_end);
  std::cout << "rendered Arena 2 far end: floor error worst " << fit2.worst_m * 1000 << " mm, RMS "
            << fit2.rms_m * 1000 << " mm over " << fit2.points << " points\n";
  EXPECT_GT(fit2.points, far_end.size() / 2);
  EXPECT_LT(fit2.worst_m, 0.030);
}

// Worst distance, pixels, between the detected markers and goal and the projections of their
// true centres, over a few box poses.
double worst_detection_error(const sim::Scenario& sc) {
  SceneRenderer r(context(), sc, 3);
  Detector det(sc.observer);
  const sim::render::CameraModel& cam = r.overhead_model();
  double worst = 0.0;
  for (double theta : {0.0, 0.5, 1.2}) {
    sim::WorldSnapshot s = empty_floor(sc);
    s.box.pose = sim::Pose2{1.2 + theta, 1.0 + 0.3 * theta, theta};
    for (const auto& rc : sc.robots) {  // robots parked out of the way
      sim::RobotSnapshot rs;
      rs.id = rc.id;
      rs.pose = sim::Pose2{0.3 + 0.3 * rc.id, 3.0, 0.0};
      rs.top_led = rc.top_led;
      s.robots.push_back(rs);
    }
    const Detections d = det.detect(r.render_overhead(s));
    if (!(d.marker_a.valid && d.marker_b.valid && d.goal.valid)) return 1e9;
    const auto centres = sim::marker_centres(sc.box, s.box.pose);
    const cv::Point2d p0 = cam.project(centres[0]), p1 = cam.project(centres[1]);
    const cv::Point2d g = cam.project(sim::goal_top_centre(sc.goal, s.goal));
    // A and B are labelled by image x; match them to the true ends.
    const double keep =
        cv::norm(d.marker_a.centroid_px - p0) + cv::norm(d.marker_b.centroid_px - p1);
    const double swap =
        cv::norm(d.marker_a.centroid_px - p1) + cv::norm(d.marker_b.centroid_px - p0);
    const cv::Point2d ta = keep <= swap ? p0 : p1, tb = keep <= swap ? p1 : p0;
    worst = std::max({worst, cv::norm(d.marker_a.centroid_px - ta),
                      cv::norm(d.marker_b.centroid_px - tb), cv::norm(d.goal.centroid_px - g)});
  }
  return worst;
}

TEST(RenderedDetection, TopFacesWithinOnePixelOfTheirProjection) {
  // Only what lies flat is seen flat: patches on the box top only and a flat goal, so each
  // blob is the image of one planar patch.
  sim::Scenario sc = sim::load_scenario("scenarios/arena1.yaml");
  sc.box.markers.on_sides = false;
  sc.goal.height_m = 0.002;
  const double worst = worst_detection_error(sc);
  std::cout << "rendered Arena 1, top patches and flat goal: worst " << worst << " px\n";
  EXPECT_LT(worst, 1.0);
}

TEST(RenderedDetection, SideFacesPullTheBlobTowardsTheCamera) {
  // As configured (patches on the top and the sides, a 0.15 m goal box) the oblique camera sees
  // side faces too: the blob centroid is that of the whole red or green silhouette, not of the
  // top face. Raw pixels are what the thesis's Observer published; this bounds the offset.
  const sim::Scenario sc = sim::load_scenario("scenarios/arena1.yaml");
  const double worst = worst_detection_error(sc);
  std::cout << "rendered Arena 1 as configured: worst " << worst
            << " px from the top-face centres\n";
  EXPECT_GT(worst, 1.0);
  EXPECT_LT(worst, 30.0);
}

}  // namespace
}  // namespace coop::observer
