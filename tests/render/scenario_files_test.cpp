// The real scenario files render scenes in which the Observer's thresholds find both markers
// and the goal, and in which every robot's eye works.
#include <gtest/gtest.h>

#include <string>

#include "coop/sim/scenario_loader.hpp"
#include "render_fixture.hpp"

namespace coop::sim::render::test {
namespace {

class ScenarioFile : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenarioFile, ObserverThresholdsFindMarkersAndGoal) {
  const Scenario sc = load_scenario("scenarios/" + GetParam());
  SceneRenderer r(context(), sc);
  const cv::Mat frame = r.render_overhead(snapshot_of(sc));
  const observer::HsvRange& red = sc.observer.red;
  const observer::HsvRange& green = sc.observer.green;
  const double min_area = sc.observer.min_blob_area_px;
  const auto reds = blobs(hsv_mask(frame, red.h_min, red.h_max, red.s_min, red.v_min), min_area);
  const auto greens =
      blobs(hsv_mask(frame, green.h_min, green.h_max, green.s_min, green.v_min), min_area);
  // Top and side patches of one end may show as one blob or two; both ends must be there.
  ASSERT_GE(reds.size(), 2u);
  ASSERT_GE(greens.size(), 1u);
  const CameraModel& cam = r.overhead_model();
  const WorldSnapshot s = snapshot_of(sc);
  EXPECT_LT(cv::norm(greens[0].centre - cam.project(Vec3{s.goal.x, s.goal.y, sc.goal.height_m})),
            25.0);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const ImageRgb eye = r.render_eye(s, static_cast<int>(i));
    EXPECT_EQ(eye.rgb.size(), static_cast<std::size_t>(sc.eye.width_px * sc.eye.height_px * 3));
  }
}

INSTANTIATE_TEST_SUITE_P(Files, ScenarioFile,
                         ::testing::Values("arena1.yaml", "arena2.yaml", "exp_a.yaml", "exp_b.yaml",
                                           "exp_c.yaml"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace coop::sim::render::test
