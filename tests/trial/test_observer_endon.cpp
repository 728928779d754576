// Experiment C's red cubes through the rendered Observer camera with the box end-on to it, and
// 10°, 20°, 30°, 60° and 90° off end-on, at near, mid and far range in Arena 2: the trial's
// detector (with its marker size map) against the projection of the true cube centres.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "coop/observer/detector.hpp"
#include "coop/platform/math.hpp"
#include "coop/sim/geometry.hpp"
#include "coop/sim/render/scene_renderer.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/trial_metrics.hpp"

namespace coop::trial {
namespace {

using sim::render::RenderContext;
using sim::render::SceneRenderer;

RenderContext& context() {
  static RenderContext* ctx = new RenderContext;  // OSMesa keeps allocations until exit
  return *ctx;
}

struct View {
  double x_m, off_deg;
  int valid = 0;        ///< markers the Observer reported
  int visible = 0;      ///< of those, seen whole (at least 0.6 of one marker's largest area)
  double worst_px = 0;  ///< worst error of a marker seen whole
  double part_px = 0;   ///< error of a marker the box partly hides
};

// Renders the box at (x, 1.0) with its axis `off_deg` from the camera's line of sight, robots
// parked out of view, and compares the detections with the true cube centres.
View look(const sim::Scenario& sc, SceneRenderer& r, observer::Detector& det, double x,
          double off_deg) {
  const sim::render::CameraModel& cam = r.overhead_model();
  const double y = 1.0;
  const double los = std::atan2(y - cam.position.y, x - cam.position.x);
  sim::WorldSnapshot s;
  s.box.pose = sim::Pose2{x, y, los + off_deg * coop::kPi / 180};
  s.goal = sc.goal.pose;
  for (const auto& rc : sc.robots) {
    sim::RobotSnapshot rs;
    rs.id = rc.id;
    rs.pose = sim::Pose2{6.0, 0.3 + 0.4 * rc.id, 0.0};
    rs.top_led = rc.top_led;
    s.robots.push_back(rs);
  }
  const observer::Detections d = det.detect(r.render_overhead(s));
  const observer::MarkerSizeMap sizes = marker_size_map(sc, cam);
  View v{x, off_deg};
  const auto tops = sim::marker_centres(sc.box, s.box.pose);  // cube top-face centres
  for (const observer::Blob* b : {&d.marker_a, &d.marker_b}) {
    if (!b->valid) continue;
    ++v.valid;
    double best = 1e9;
    for (const sim::Vec3& top : tops) {
      const sim::Vec3 centre{top.x, top.y, top.z - sc.box.markers.size_m / 2};
      best = std::min(best, cv::norm(b->centroid_px - cam.project(centre)));
    }
    if (b->area_px >= 0.6 * sizes.area_at(b->centroid_px)) {
      ++v.visible;
      v.worst_px = std::max(v.worst_px, best);
    } else {
      v.part_px = std::max(v.part_px, best);
    }
  }
  return v;
}

TEST(ObserverEndOn, CubesWithinThreePixelsWhereSeenAndTheHiddenOneInvalid) {
  const sim::Scenario sc = sim::load_scenario("scenarios/exp_c.yaml");
  SceneRenderer r(context(), sc, 11);
  int whole_pairs = 0;
  for (double x : {1.6, 3.2, 5.0}) {  // near, mid, far
    for (double off : {0.0, 10.0, 20.0, 30.0, 60.0, 90.0}) {
      observer::Detector det(sc.observer);  // a fresh Observer: no identity carried over
      det.set_marker_sizes(marker_size_map(sc, r.overhead_model()));
      const View v = look(sc, r, det, x, off);
      std::cout << "x " << x << " m, " << off << "° off end-on: " << v.valid << " valid, "
                << v.visible << " whole, worst " << v.worst_px << " px; partly hidden " << v.part_px
                << " px\n";
      SCOPED_TRACE("x " + std::to_string(x) + " off " + std::to_string(off));
      EXPECT_LT(v.worst_px, 3.0);
      if (off == 0.0) {
        // End-on, the taller box hides the far cube: one marker, never a stale second one.
        EXPECT_EQ(v.valid, 1);
      } else {
        EXPECT_GE(v.valid, 1);
      }
      if (v.visible == 2) ++whole_pairs;
    }
  }
  // The cube stands against the end face, lower than the box: up to 60° off end-on the box
  // hides part of the far one (the Observer reports what shows of it, 5–14 px from the cube's
  // centre: docs/observer.md); broadside both are seen whole at every range.
  EXPECT_GE(whole_pairs, 3);
}

}  // namespace
}  // namespace coop::trial
