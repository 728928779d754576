// Projected sensing against the pixel pipeline on the same world snapshots: the Observer's points
// (rendered 1920×1080 frames with noise through the real detector, against the projection) and
// the eyes' red-blob readings (rendered eye frames through detect_red_blob, against the
// projected scan), for A, B, C and D: the start, poses from a trial, near / mid / far, turned
// and end-on, partly hidden by the robots. Prints the error table docs/experiments.md quotes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "coop/behaviors/red_blob.hpp"
#include "coop/observer/detector.hpp"
#include "coop/platform/math.hpp"
#include "coop/sim/projected/projected_sensing.hpp"
#include "coop/sim/render/scene_renderer.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "coop/sim/world.hpp"
#include "coop/trial/trial.hpp"
#include "coop/trial/trial_metrics.hpp"
#include "trial_context.hpp"

namespace coop::sim {
namespace {

render::RenderContext& context() {
  static render::RenderContext ctx;
  return ctx;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  return v[i];
}

/// The box moved to `to` with the robots carried along rigidly.
WorldSnapshot moved(const WorldSnapshot& s, const Pose2& to) {
  WorldSnapshot out = s;
  const double d = to.theta - s.box.pose.theta, c = std::cos(d), sn = std::sin(d);
  out.box.pose = to;
  for (RobotSnapshot& r : out.robots) {
    const double dx = r.pose.x - s.box.pose.x, dy = r.pose.y - s.box.pose.y;
    r.pose = Pose2{to.x + c * dx - sn * dy, to.y + sn * dx + c * dy, r.pose.theta + d};
  }
  return out;
}

bool inside(const Scenario& sc, const WorldSnapshot& s) {
  auto in = [&](double x, double y, double m) {
    return x > m && y > m && x < sc.arena.width_m - m && y < sc.arena.length_m - m;
  };
  const double reach = 0.5 * sc.box.length_m + 0.12;
  if (!in(s.box.pose.x, s.box.pose.y, reach)) return false;
  if (std::hypot(s.box.pose.x - s.goal.x, s.box.pose.y - s.goal.y) < reach + 0.15) return false;
  for (const RobotSnapshot& r : s.robots) {
    if (!in(r.pose.x, r.pose.y, 0.08)) return false;
    if (std::hypot(r.pose.x - s.goal.x, r.pose.y - s.goal.y) < 0.22) return false;
  }
  return true;
}

/// Start, poses from a projected trial, and the box near / mid / far, turned and end-on.
std::vector<WorldSnapshot> snapshots(const Scenario& sc) {
  std::vector<WorldSnapshot> out;
  World world(sc, 7);
  const WorldSnapshot start = world.snapshot();
  out.push_back(start);
  Scenario fast = sc;
  fast.experiment.observer.mode = fast.eye.mode = SensingMode::kProjected;
  trial::TrialOptions opt;
  const trial::TrialOutput run =
      trial::run_trial(fast, opt, coop::test_support::trial_render_context());
  const auto& samples = run.trace.samples;
  for (std::size_t i = 1; i < samples.size(); i += std::max<std::size_t>(1, samples.size() / 12)) {
    WorldSnapshot s = start;
    s.box.pose = samples[i].box;
    s.goal = Pose2{samples[i].goal_truth.x, samples[i].goal_truth.y, start.goal.theta};
    for (std::size_t r = 0; r < s.robots.size() && r < samples[i].robots.size(); ++r)
      s.robots[r].pose = samples[i].robots[r];
    out.push_back(s);
  }
  for (double fy : {0.2, 0.5, 0.8})
    for (double fx : {0.3, 0.7})
      for (double deg : {0.0, 30.0, 90.0, 135.0}) {
        const WorldSnapshot s = moved(
            start, Pose2{fx * sc.arena.width_m, fy * sc.arena.length_m, deg * coop::kPi / 180.0});
        if (inside(sc, s)) out.push_back(s);
      }
  return out;
}

struct Tally {
  std::vector<double> err_px;  // Observer points seen by both
  int frames = 0, agree = 0;   // Observer frames; with the same points seen
  std::vector<double> eye_err_px;
  int eye_frames = 0, eye_agree = 0;
  std::vector<double> led_area_px,
      led_area_diff_px;  // robot LEDs seen by both: pixels, − projected
};

PixelPoint point(const observer::Blob& b) {
  PixelPoint p;
  p.valid = b.valid;
  p.x_px = b.centroid_px.x;
  p.y_px = b.centroid_px.y;
  return p;
}

double dist(const PixelPoint& a, const PixelPoint& b) {
  return std::hypot(a.x_px - b.x_px, a.y_px - b.y_px);
}

void compare_observer(const observer::Detections& px, const observer::Detections& pr, Tally& t) {
  ++t.frames;
  bool same = true;
  // Markers as an unordered pair (the pixel detector without history labels by x).
  const PixelPoint pa = point(px.marker_a), pb = point(px.marker_b);
  const PixelPoint qa = point(pr.marker_a), qb = point(pr.marker_b);
  const int n_px = pa.valid + pb.valid, n_pr = qa.valid + qb.valid;
  if (n_px != n_pr) same = false;
  if (n_px == 2 && n_pr == 2) {
    const double straight = dist(pa, qa) + dist(pb, qb), crossed = dist(pa, qb) + dist(pb, qa);
    if (straight <= crossed) {
      t.err_px.push_back(dist(pa, qa));
      t.err_px.push_back(dist(pb, qb));
    } else {
      t.err_px.push_back(dist(pa, qb));
      t.err_px.push_back(dist(pb, qa));
    }
  } else if (n_px == 1 && n_pr == 1) {
    t.err_px.push_back(dist(pa.valid ? pa : pb, qa.valid ? qa : qb));
  }
  const PixelPoint g = point(px.goal), h = point(pr.goal);
  if (g.valid != h.valid) same = false;
  if (g.valid && h.valid) t.err_px.push_back(dist(g, h));
  for (std::size_t i = 0; i < px.robots.size() && i < pr.robots.size(); ++i) {
    const PixelPoint r = point(px.robots[i].second), s = point(pr.robots[i].second);
    if (r.valid != s.valid) {
      same = false;
      std::printf("  robot %d LED seen %d/%d (pixels/projected), area %.1f/%.1f px²\n",
                  px.robots[i].first, r.valid, s.valid, px.robots[i].second.area_px,
                  pr.robots[i].second.area_px);
    }
    if (r.valid && s.valid) {
      t.err_px.push_back(dist(r, s));
      t.led_area_px.push_back(px.robots[i].second.area_px);
      t.led_area_diff_px.push_back(px.robots[i].second.area_px - pr.robots[i].second.area_px);
    }
  }
  if (same) {
    ++t.agree;
  } else {
    std::printf(
        "  validity differs: markers %d/%d goal %d/%d (pixels/projected) red blobs %d/%d; "
        "A (%.1f %.1f %.0f) B (%.1f %.1f %.0f) / A (%.1f %.1f %.0f) B (%.1f %.1f %.0f)\n",
        n_px, n_pr, g.valid, h.valid, px.red_candidates, pr.red_candidates, pa.x_px, pa.y_px,
        px.marker_a.area_px, pb.x_px, pb.y_px, px.marker_b.area_px, qa.x_px, qa.y_px,
        pr.marker_a.area_px, qb.x_px, qb.y_px, pr.marker_b.area_px);
  }
}

void compare_eye(const RedBlob& px, const RedBlob& pr, int width_px, Tally& t) {
  ++t.eye_frames;
  if (px.seen == pr.seen && px.dark == pr.dark && px.side == pr.side) ++t.eye_agree;
  if (px.seen && pr.seen) t.eye_err_px.push_back(0.5 * width_px * std::abs(px.column - pr.column));
  if (px.seen != pr.seen ||
      (px.seen && pr.seen && 0.5 * width_px * std::abs(px.column - pr.column) > 3))
    std::printf("  eye differs: seen %d/%d red px %d/%d column %.3f/%.3f\n", px.seen, pr.seen,
                px.red_pixels, pr.red_pixels, px.column, pr.column);
}

Tally run_scenario(const std::string& file, EyeLens lens) {
  // Both lenses explicitly: the lab files' eye is the wide one, so the pinhole arm must ask.
  const std::vector<Override> overrides =
      lens == EyeLens::kEquisolid
          ? std::vector<Override>{{"eye.lens", "equisolid"}, {"eye.hfov_deg", "131"}}
          : std::vector<Override>{{"eye.lens", "pinhole"}, {"eye.hfov_deg", "94"}};
  const Scenario sc = load_scenario(file, overrides);
  render::SceneRenderer renderer(context(), sc, 11);
  const auto sizes = trial::marker_size_map(sc, renderer.overhead_model());
  projected::ProjectedObserver proj(
      sc, renderer.overhead_model(), [&sizes] { return sizes; }, 1);
  projected::ProjectedEye eye(sc);
  const RedBlobConfig blob_config = RedBlobConfig::from_params(sc.behavior);
  Tally t;
  for (const WorldSnapshot& s : snapshots(sc)) {
    observer::Detector detector(sc.observer);
    detector.set_marker_sizes(sizes);
    compare_observer(detector.detect(renderer.render_overhead(s)), proj.detect_exact(s), t);
    for (int i = 0; i < static_cast<int>(s.robots.size()); ++i) {
      ImageRgb drawn, projected_frame;
      renderer.render_eye(s, i, drawn);
      eye.read(s, i, projected_frame);
      compare_eye(detect_red_blob(drawn, blob_config),
                  detect_red_blob(projected_frame, blob_config), sc.eye.width_px, t);
    }
  }
  std::printf("| %s | %s | %d | %.2f | %.2f | %.1f %% | %d | %.2f | %.2f | %.1f %% |\n",
              file.c_str(), lens == EyeLens::kEquisolid ? "equisolid" : "pinhole", t.frames,
              percentile(t.err_px, 0.5), percentile(t.err_px, 0.99),
              100.0 * t.agree / std::max(1, t.frames), t.eye_frames, percentile(t.eye_err_px, 0.5),
              percentile(t.eye_err_px, 0.99), 100.0 * t.eye_agree / std::max(1, t.eye_frames));
  return t;
}

void add(Tally& all, const Tally& t) {
  all.err_px.insert(all.err_px.end(), t.err_px.begin(), t.err_px.end());
  all.frames += t.frames;
  all.agree += t.agree;
  all.eye_err_px.insert(all.eye_err_px.end(), t.eye_err_px.begin(), t.eye_err_px.end());
  all.eye_frames += t.eye_frames;
  all.eye_agree += t.eye_agree;
  all.led_area_px.insert(all.led_area_px.end(), t.led_area_px.begin(), t.led_area_px.end());
  all.led_area_diff_px.insert(all.led_area_diff_px.end(), t.led_area_diff_px.begin(),
                              t.led_area_diff_px.end());
}

TEST(ProjectedEquivalence, PointsAndValidityMatchThePixelPipeline) {
  std::printf(
      "| scenario | eye lens | Observer frames | point error median px | p99 px | validity agrees "
      "| eye frames | eye column error median px | p99 px | eye reading agrees |\n");
  std::array<Tally, 2> all;  // per eye lens; the Observer is the same camera in both
  for (const char* f : {"scenarios/exp_a.yaml", "scenarios/exp_b.yaml", "scenarios/exp_c.yaml",
                        "scenarios/exp_d.yaml"}) {
    add(all[0], run_scenario(f, EyeLens::kPinhole));
    add(all[1], run_scenario(f, EyeLens::kEquisolid));
  }
  // The robot-LED area rule (min_blob_area_px) near its threshold: pixel area − projected.
  std::vector<double> small, per_perimeter;
  for (std::size_t i = 0; i < all[0].led_area_px.size(); ++i)
    per_perimeter.push_back(all[0].led_area_diff_px[i] /
                            (2 * std::sqrt(coop::kPi * all[0].led_area_px[i])));
  std::printf(
      "robot LED area: median %.1f px²; (pixels − projected) / disc perimeter: median %.3f px, p10 "
      "%.3f, p90 %.3f\n",
      percentile(all[0].led_area_px, 0.5), percentile(per_perimeter, 0.5),
      percentile(per_perimeter, 0.1), percentile(per_perimeter, 0.9));
  for (std::size_t i = 0; i < all[0].led_area_px.size(); ++i)
    if (all[0].led_area_px[i] < 60) small.push_back(all[0].led_area_diff_px[i]);
  std::printf(
      "robot LEDs seen in both: %zu, area pixels − projected: median %.2f px², p1 %.2f, "
      "p99 %.2f; under 60 px²: %zu, median %.2f, min %.2f, max %.2f\n",
      all[0].led_area_px.size(), percentile(all[0].led_area_diff_px, 0.5),
      percentile(all[0].led_area_diff_px, 0.01), percentile(all[0].led_area_diff_px, 0.99),
      small.size(), percentile(small, 0.5), percentile(small, 0.0), percentile(small, 1.0));
  for (const Tally& t : all) {
    ASSERT_GT(t.frames, 100);
    EXPECT_LE(percentile(t.err_px, 0.5), 1.0);
    EXPECT_LE(percentile(t.err_px, 0.99), 3.0);
    EXPECT_GE(static_cast<double>(t.agree) / t.frames, 0.99);
  }
  // Both eyes: the same bounds. The wide lens's image corners lie beyond its pinhole source
  // and take the source's edge pixels (eye_lens.hpp); the projected eye counts that smear.
  for (const Tally& t : all) {
    EXPECT_LE(percentile(t.eye_err_px, 0.5), 1.0);
    EXPECT_LE(percentile(t.eye_err_px, 0.99), 3.0);
    EXPECT_GE(static_cast<double>(t.eye_agree) / t.eye_frames, 0.99);
  }
  std::printf(
      "eye (equisolid) all scenarios: %d frames, column error median %.2f px, p99 %.2f px, "
      "agrees %.1f %%\n",
      all[1].eye_frames, percentile(all[1].eye_err_px, 0.5), percentile(all[1].eye_err_px, 0.99),
      100.0 * all[1].eye_agree / std::max(1, all[1].eye_frames));
}

}  // namespace
}  // namespace coop::sim
