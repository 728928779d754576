// The projected Observer's error model against the pixel detector's error, frame by frame: the
// same sequence of world snapshots (a trial's Observer frames, A and B, the calibration set) is
// rendered with sensor noise and detected, and projected with the model's noise; each point's
// error is its distance from the noise-free projection. The two must have the same statistics:
// bias, SD, frame-to-frame step at rest and in motion, lag-1 autocorrelation. Prints the table
// docs/experiments.md quotes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "coop/observer/detector.hpp"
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

/// The Observer frames of a projected trial of `sc` as snapshots, then the last one held for
/// `rest` more frames (the box and robots still).
std::vector<WorldSnapshot> trial_frames(const Scenario& sc, int rest) {
  World world(sc, 7);
  const WorldSnapshot start = world.snapshot();
  Scenario fast = sc;
  fast.experiment.observer.mode = fast.eye.mode = SensingMode::kProjected;
  const trial::TrialOutput run =
      trial::run_trial(fast, trial::TrialOptions{}, coop::test_support::trial_render_context());
  std::vector<WorldSnapshot> out;
  for (const trial::TraceSample& t : run.trace.samples) {
    WorldSnapshot s = start;
    s.time_s = t.time_s;
    s.box.pose = t.box;
    s.goal = Pose2{t.goal_truth.x, t.goal_truth.y, start.goal.theta};
    for (std::size_t r = 0; r < s.robots.size() && r < t.robots.size(); ++r)
      s.robots[r].pose = t.robots[r];
    out.push_back(s);
  }
  for (int i = 0; i < rest && !out.empty(); ++i) out.push_back(out.back());
  return out;
}

/// One frame's points: the two markers, the goal, each robot LED (empty when not seen).
using Points = std::vector<std::optional<cv::Point2d>>;

Points points(const observer::Detections& d) {
  auto p = [](const observer::Blob& b) {
    return b.valid ? std::optional<cv::Point2d>(b.centroid_px) : std::nullopt;
  };
  Points out{p(d.marker_a), p(d.marker_b), p(d.goal)};
  for (const auto& r : d.robots) out.push_back(p(r.second));
  return out;
}

double dist(const std::optional<cv::Point2d>& a, const std::optional<cv::Point2d>& b) {
  return a && b ? cv::norm(*a - *b) : 1e9;
}

/// The markers of `p` put in the order of `ref`'s (the nearer pairing).
void pair_markers(const Points& ref, Points& p) {
  if (dist(ref[0], p[1]) + dist(ref[1], p[0]) < dist(ref[0], p[0]) + dist(ref[1], p[1]))
    std::swap(p[0], p[1]);
}

/// Error statistics, pixels, pooled over the points and both axes.
struct Stats {
  double bias_x = 0, bias_y = 0;  ///< mean error
  double sd = 0;                  ///< SD of the error about its mean
  double rest_step = 0;           ///< SD of the frame-to-frame change, point still (< 0.01 px)
  double move_step = 0;           ///< the same, point moved ≥ 2 px
  double lag1 = 0;                ///< lag-1 autocorrelation of the error, frames in motion
  int n = 0, rest_n = 0, move_n = 0;
};

struct Accumulator {
  std::vector<cv::Point2d> err;
  std::vector<double> rest, move;                // step components
  std::vector<std::pair<double, double>> pairs;  // (e[t-1], e[t]) components, in motion

  Stats stats() const {
    Stats s;
    s.n = static_cast<int>(err.size());
    for (const cv::Point2d& e : err) {
      s.bias_x += e.x / s.n;
      s.bias_y += e.y / s.n;
    }
    double v = 0;
    for (const cv::Point2d& e : err)
      v += (e.x - s.bias_x) * (e.x - s.bias_x) + (e.y - s.bias_y) * (e.y - s.bias_y);
    s.sd = std::sqrt(v / std::max(1, 2 * s.n - 1));
    auto rms = [](const std::vector<double>& x) {
      double q = 0;
      for (double a : x) q += a * a;
      return std::sqrt(q / std::max<std::size_t>(1, x.size()));
    };
    s.rest_step = rms(rest);
    s.move_step = rms(move);
    s.rest_n = static_cast<int>(rest.size()) / 2;
    s.move_n = static_cast<int>(move.size()) / 2;
    double ma = 0, mb = 0;
    for (const auto& [a, b] : pairs) {
      ma += a / pairs.size();
      mb += b / pairs.size();
    }
    double sab = 0, saa = 0, sbb = 0;
    for (const auto& [a, b] : pairs) {
      sab += (a - ma) * (b - mb);
      saa += (a - ma) * (a - ma);
      sbb += (b - mb) * (b - mb);
    }
    s.lag1 = saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0;
    return s;
  }
};

/// Point k of frame t, seen in both.
void add_point(const std::vector<Points>& measured, const std::vector<Points>& exact, std::size_t t,
               std::size_t k, Accumulator& acc) {
  const cv::Point2d e = *measured[t][k] - *exact[t][k];
  acc.err.push_back(e);
  if (t == 0 || !exact[t - 1][k] || !measured[t - 1][k]) return;
  const cv::Point2d prev = *measured[t - 1][k] - *exact[t - 1][k];
  const double moved = cv::norm(*exact[t][k] - *exact[t - 1][k]);
  std::vector<double>* step = moved < 0.01 ? &acc.rest : moved >= 2.0 ? &acc.move : nullptr;
  if (step) {
    step->push_back(e.x - prev.x);
    step->push_back(e.y - prev.y);
  }
  if (moved >= 2.0) {
    acc.pairs.emplace_back(prev.x, e.x);
    acc.pairs.emplace_back(prev.y, e.y);
  }
}

/// The points compared: the markers (the box's path), the goal, the robot LEDs, and all.
enum Kind { kMarkers, kGoal, kLeds, kAll, kKinds };
const char* const kKindNames[kKinds] = {"markers", "goal", "robot LEDs", "all points"};
using Accumulators = std::array<Accumulator, kKinds>;

/// Adds a sequence: `measured[t]` against `exact[t]`, point by point.
void add(const std::vector<Points>& measured, const std::vector<Points>& exact,
         Accumulators& accs) {
  for (std::size_t t = 0; t < exact.size(); ++t) {
    for (std::size_t k = 0; k < exact[t].size() && k < measured[t].size(); ++k) {
      if (!exact[t][k] || !measured[t][k]) continue;
      for (Accumulator* acc : {&accs[k < 2 ? kMarkers : k == 2 ? kGoal : kLeds], &accs[kAll]})
        add_point(measured, exact, t, k, *acc);
    }
  }
}
/// Pixels, the projected model, and the model this one replaced (a fresh 0.3 px Gaussian every
/// frame) over the same frames of each scenario.
void measure(const char* file, Accumulators& pixels, Accumulators& model, Accumulators& iid) {
  const Scenario sc = load_scenario(file);
  const Scenario iid_sc = load_scenario(file, {{"observer.projected_noise_px", "0.3"},
                                               {"observer.projected_noise_corr_px", "0"},
                                               {"observer.projected_noise_frame_px", "0"}});
  const std::vector<WorldSnapshot> frames = trial_frames(sc, 40);
  render::SceneRenderer renderer(context(), sc, 11);
  const auto sizes = trial::marker_size_map(sc, renderer.overhead_model());
  observer::Detector detector(sc.observer);
  detector.set_marker_sizes(sizes);
  auto observer = [&](const Scenario& s) {
    return projected::ProjectedObserver(
        s, renderer.overhead_model(), [&sizes] { return sizes; }, 11);
  };
  projected::ProjectedObserver noisy = observer(sc), old = observer(iid_sc), exact = observer(sc);
  std::vector<Points> px, pr, po, ex;
  std::uint32_t seq = 0;
  for (const WorldSnapshot& s : frames) {
    ex.push_back(points(exact.detect_exact(s)));
    if (ex.size() > 1) pair_markers(ex[ex.size() - 2], ex.back());
    px.push_back(points(detector.detect(renderer.render_overhead(s), seq, s.time_s)));
    pr.push_back(points(noisy.detect(s, seq, s.time_s)));
    po.push_back(points(old.detect(s, seq, s.time_s)));
    for (Points* p : {&px.back(), &pr.back(), &po.back()}) pair_markers(ex.back(), *p);
    ++seq;
  }
  add(px, ex, pixels);
  add(pr, ex, model);
  add(po, ex, iid);
}

void print(const char* kind, const char* what, const Stats& s) {
  std::printf("| %s | %s | %d | %+.3f | %+.3f | %.3f | %.3f (%d) | %.3f (%d) | %.2f |\n", kind,
              what, s.n, s.bias_x, s.bias_y, s.sd, s.rest_step, s.rest_n, s.move_step, s.move_n,
              s.lag1);
}

/// What of `m` is outside the tolerances around the pixel figures `p` (empty: nothing).
/// Tolerances: a quarter of the pixel figure (0.4 of it at rest, where it is 0.03 px), 0.1 px of
/// bias, 0.15 of lag-1 autocorrelation.
std::string mismatch(const Stats& p, const Stats& m) {
  std::string out;
  auto check = [&](const char* what, double a, double b, double tol) {
    if (!(std::abs(a - b) <= tol)) out += std::string(what) + " ";
  };
  check("bias_x", m.bias_x, p.bias_x, 0.1);
  check("bias_y", m.bias_y, p.bias_y, 0.1);
  check("sd", m.sd, p.sd, 0.25 * p.sd);
  check("rest_step", m.rest_step, p.rest_step, 0.4 * p.rest_step);
  check("move_step", m.move_step, p.move_step, 0.25 * p.move_step);
  check("lag1", m.lag1, p.lag1, 0.15);
  return out;
}

TEST(ProjectedNoise, ErrorModelMatchesThePixelDetector) {
  Accumulators pixels, model, iid;
  for (const char* f : {"scenarios/exp_a.yaml", "scenarios/exp_b.yaml"})
    measure(f, pixels, model, iid);
  std::printf(
      "| points | source | points | bias x px | bias y px | SD px | step at rest px (pairs) | "
      "step in motion px (pairs) | lag-1 autocorrelation in motion |\n|---|---|---|---|---|---|---|"
      "---|---|\n");
  for (int k = 0; k < kKinds; ++k) {
    print(kKindNames[k], "pixels", pixels[k].stats());
    print(kKindNames[k], "projected model", model[k].stats());
    print(kKindNames[k], "i.i.d. 0.3 px (the model before)", iid[k].stats());
  }
  // The markers make the box's path (PE counts every step of it); all points pooled as well.
  for (const Kind k : {kMarkers, kAll}) {
    SCOPED_TRACE(kKindNames[k]);
    const Stats p = pixels[k].stats();
    ASSERT_GT(p.rest_n, 300);
    ASSERT_GT(p.move_n, 300);
    EXPECT_EQ(mismatch(p, model[k].stats()), "");
    // The same test tells the model before from the pixels.
    EXPECT_NE(mismatch(p, iid[k].stats()), "");
  }
}

}  // namespace
}  // namespace coop::sim
