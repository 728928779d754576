#include "coop/trial/trial_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "coop/observer/floor_mapper.hpp"
#include "coop/sim/geometry.hpp"

namespace coop::trial {
namespace {

// TEMPORARY: the metric formulas belong to coop::observer (metrics); these stand in until its
// API lands, and will be replaced by calls to it.
struct P2 {
  double x, y;
};

double path_length(const std::vector<P2>& pts) {
  double d = 0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    d += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
  return d;
}

double angle_between_deg(P2 a, P2 b) {
  const double na = std::hypot(a.x, a.y), nb = std::hypot(b.x, b.y);
  if (na <= 0 || nb <= 0) return 0.0;
  const double c = std::clamp((a.x * b.x + a.y * b.y) / (na * nb), -1.0, 1.0);
  return std::abs(std::acos(c)) * 180.0 / M_PI;
}

void fill(MetricSet& m, const std::vector<P2>& centroids, const std::vector<P2>& axis, P2 goal,
          double scale_to_mm, double final_mm) {
  if (centroids.size() < 2) return;
  const double d_opt = std::hypot(goal.x - centroids.front().x, goal.y - centroids.front().y);
  const double d_act = path_length(centroids);
  m.path_efficiency = d_act > 0 ? std::min(1.0, d_opt / d_act) : kNaN;
  (void)scale_to_mm;
  if (axis.size() >= 2) {
    m.angular_displacement_deg = angle_between_deg(axis.front(), axis.back());
    double cad = 0;
    for (std::size_t i = 1; i < axis.size(); ++i) cad += angle_between_deg(axis[i - 1], axis[i]);
    m.cumulative_ad_deg = cad;
  }
  m.final_distance_mm = final_mm;
}

// Samples at regular intervals (every `dt` seconds of the trace) plus the last sample.
std::vector<const TraceSample*> regular_samples(const TrialTrace& trace, double dt) {
  std::vector<const TraceSample*> out;
  double next = -1e300;
  for (const TraceSample& s : trace.samples)
    if (s.time_s + 1e-9 >= next) {
      out.push_back(&s);
      next = (out.size() == 1 ? s.time_s : next) + dt;
    }
  if (!trace.samples.empty() && out.back() != &trace.samples.back())
    out.push_back(&trace.samples.back());
  return out;
}

std::optional<P2> floor_of(const sim::render::CameraModel& cam, const PixelPoint& px,
                           double height_m);

}  // namespace

TrialMetrics compute_trial_metrics(const sim::Scenario& sc, const sim::render::CameraModel& camera,
                                   const TrialTrace& trace, double completion_time_s) {
  TrialMetrics m;
  m.observer.completion_time_s = completion_time_s;
  m.truth.completion_time_s = completion_time_s;
  const std::vector<const TraceSample*> samples =
      regular_samples(trace, sc.experiment.metrics_sample_s);
  if (samples.empty()) return m;

  // Ground truth, metres.
  {
    std::vector<P2> c, axis;
    for (const TraceSample* s : samples) {
      c.push_back(P2{s->box.x, s->box.y});
      axis.push_back(P2{s->markers[0].x - s->markers[1].x, s->markers[0].y - s->markers[1].y});
    }
    const TraceSample& last = *samples.back();
    const P2 goal{last.goal_truth.x, last.goal_truth.y};
    fill(m.truth, c, axis, goal, 1000.0,
         1000.0 * std::hypot(last.box.x - goal.x, last.box.y - goal.y));
  }
  // Observer, pixels; frames where a marker or the goal was not seen are skipped.
  {
    std::vector<P2> c, axis;
    P2 goal{0, 0};
    bool have_prev = false;
    P2 prev_a{0, 0};
    const TraceSample* last_valid = nullptr;
    for (const TraceSample* s : samples) {
      if (!s->marker_a.valid || !s->marker_b.valid || !s->goal.valid) continue;
      P2 a{s->marker_a.x_px, s->marker_a.y_px}, b{s->marker_b.x_px, s->marker_b.y_px};
      // The Observer does not tell the markers apart: keep identity by nearest to the last A.
      if (have_prev &&
          std::hypot(a.x - prev_a.x, a.y - prev_a.y) > std::hypot(b.x - prev_a.x, b.y - prev_a.y))
        std::swap(a, b);
      prev_a = a;
      have_prev = true;
      c.push_back(P2{(a.x + b.x) / 2, (a.y + b.y) / 2});
      axis.push_back(P2{a.x - b.x, a.y - b.y});
      goal = P2{s->goal.x_px, s->goal.y_px};
      last_valid = s;
    }
    double final_mm = kNaN;
    if (last_valid) {
      const PixelPoint mid{(last_valid->marker_a.x_px + last_valid->marker_b.x_px) / 2,
                           (last_valid->marker_a.y_px + last_valid->marker_b.y_px) / 2, true};
      const auto bc = floor_of(camera, mid, sc.box.height_m);
      const auto gc = floor_of(camera, last_valid->goal, sc.goal.height_m);
      if (bc && gc) final_mm = 1000.0 * std::hypot(bc->x - gc->x, bc->y - gc->y);
    }
    fill(m.observer, c, axis, goal, 1.0, final_mm);
  }
  return m;
}

namespace {
// The simulated camera's exact model as a calibration (what a perfect checkerboard run gives).
std::optional<P2> floor_of(const sim::render::CameraModel& cam, const PixelPoint& px,
                           double height_m) {
  observer::CameraCalibration cal;
  cal.image_size = cv::Size(cam.width_px, cam.height_px);
  cal.camera_matrix = cam.K;
  for (int i = 0; i < 5; ++i) cal.distortion[i] = cam.dist.at<double>(0, i);
  cal.has_floor = true;
  cal.rvec = cam.rvec;
  cal.tvec = cam.tvec;
  const observer::FloorMapper mapper(cal);
  const auto p = mapper.pixel_to_floor(cv::Point2d(px.x_px, px.y_px), height_m);
  if (!p) return std::nullopt;
  return P2{p->x, p->y};
}
}  // namespace

}  // namespace coop::trial
