#include "coop/observer/metrics.hpp"
#include "coop/platform/math.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace coop::observer {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Index of the last sample the path includes, and whether the goal was reached there.
std::pair<std::size_t, bool> path_end(const std::vector<TraceSample>& trace,
                                      const MetricsOptions& o) {
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const TraceSample& s = trace[i];
    if (s.stop) return {i, true};
    if (o.goal_radius > 0.0 && s.markers_valid() && s.goal_valid &&
        cv::norm(s.box_centroid() - s.goal) <= o.goal_radius)
      return {i, true};
  }
  return {trace.size() - 1, false};
}

/// The goal as last seen at or before `i`, else as first seen after it.
std::optional<cv::Point2d> goal_near(const std::vector<TraceSample>& trace, std::size_t i) {
  for (std::size_t k = i + 1; k-- > 0;)
    if (trace[k].goal_valid) return trace[k].goal;
  for (std::size_t k = i + 1; k < trace.size(); ++k)
    if (trace[k].goal_valid) return trace[k].goal;
  return std::nullopt;
}

}  // namespace

double axis_angle_deg(const TraceSample& from, const TraceSample& to) {
  const cv::Point2d a = from.marker_a - from.marker_b, b = to.marker_a - to.marker_b;
  // atan2(|a×b|, a·b) = arccos of the normalised dot product, without its loss of precision
  // near 0° and 180°.
  return std::atan2(std::abs(a.cross(b)), a.dot(b)) * 180.0 / coop::kPi;
}

std::vector<TraceSample> keep_marker_identity(std::vector<TraceSample> trace) {
  const TraceSample* prev = nullptr;
  for (TraceSample& s : trace) {
    if (!s.markers_valid()) continue;
    if (prev != nullptr) {
      const double keep =
          cv::norm(s.marker_a - prev->marker_a) + cv::norm(s.marker_b - prev->marker_b);
      const double swap =
          cv::norm(s.marker_a - prev->marker_b) + cv::norm(s.marker_b - prev->marker_a);
      if (swap < keep) std::swap(s.marker_a, s.marker_b);
    }
    prev = &s;
  }
  return trace;
}

TrialMetrics compute_metrics(const std::vector<TraceSample>& raw, const MetricsOptions& options) {
  TrialMetrics m;
  m.path_efficiency = m.final_distance = kNaN;
  if (raw.empty()) return m;
  const std::vector<TraceSample> trace = keep_marker_identity(raw);
  const auto [end, reached] = path_end(trace, options);
  m.reached_goal = reached;
  m.completion_time_s = trace[end].t_s - trace.front().t_s;

  // Samples on a regular grid from the trial start, plus the end sample itself.
  std::vector<std::size_t> picked;
  const double t0 = trace.front().t_s;
  double next_tick = t0;
  for (std::size_t i = 0; i <= end; ++i) {
    if (!trace[i].markers_valid()) continue;
    const bool due = options.sample_interval_s <= 0.0 || trace[i].t_s >= next_tick - 1e-9;
    if (due || i == end) picked.push_back(i);
    if (due && options.sample_interval_s > 0.0) {
      while (next_tick <= trace[i].t_s + 1e-9) next_tick += options.sample_interval_s;
    }
  }
  if (picked.empty()) return m;
  m.ok = true;

  const TraceSample& first = trace[picked.front()];
  const TraceSample& last = trace[picked.back()];
  for (std::size_t k = 0; k < picked.size(); ++k) {
    const TraceSample& s = trace[picked[k]];
    m.path.push_back(s.box_centroid());
    m.path_t_s.push_back(s.t_s);
    if (k > 0) {
      m.d_actual += cv::norm(m.path[k] - m.path[k - 1]);
      m.cumulative_angular_displacement_deg += axis_angle_deg(trace[picked[k - 1]], s);
    }
  }
  m.angular_displacement_deg = axis_angle_deg(first, last);

  if (const auto goal = goal_near(trace, picked.back()))
    m.final_distance = cv::norm(last.box_centroid() - *goal);
  if (const auto goal = goal_near(trace, picked.front())) {
    // The optimal path runs straight into the goal region, whose radius is where this box
    // entered it: a path that stops 160 px short is not penalised for the 160 px.
    const double entered_at = reached && !std::isnan(m.final_distance) ? m.final_distance : 0.0;
    m.d_optimal = std::max(0.0, cv::norm(first.box_centroid() - *goal) - entered_at);
    if (m.d_actual > 0.0) m.path_efficiency = m.d_optimal / m.d_actual;
  } else {
    m.d_optimal = kNaN;
  }
  return m;
}

TraceSample trace_sample(const Detections& d, double t_s, bool stop) {
  TraceSample s;
  s.t_s = t_s;
  s.marker_a = d.marker_a.centroid_px;
  s.marker_b = d.marker_b.centroid_px;
  s.goal = d.goal.centroid_px;
  s.a_valid = d.marker_a.valid;
  s.b_valid = d.marker_b.valid;
  s.goal_valid = d.goal.valid;
  s.stop = stop;
  return s;
}

std::vector<TraceSample> to_floor(const std::vector<TraceSample>& pixels, const FloorMapper& mapper,
                                  double marker_height_m, double goal_height_m) {
  std::vector<TraceSample> out;
  out.reserve(pixels.size());
  auto map = [&](cv::Point2d& p, bool& valid, double h) {
    if (!valid) return;
    const auto f = mapper.pixel_to_floor(p, h);
    valid = f.has_value();
    p = f ? *f : cv::Point2d();
  };
  for (TraceSample s : pixels) {
    map(s.marker_a, s.a_valid, marker_height_m);
    map(s.marker_b, s.b_valid, marker_height_m);
    map(s.goal, s.goal_valid, goal_height_m);
    if (s.centroid) {
      bool ok = true;
      map(*s.centroid, ok, marker_height_m);
      if (!ok) s.centroid.reset();
    }
    out.push_back(s);
  }
  return out;
}

TrialEvaluation evaluate_trial(const std::vector<TraceSample>& observer_px,
                               const std::vector<TraceSample>& truth_m, const FloorMapper* mapper,
                               const MetricsOptions& px_options, const MetricsOptions& m_options,
                               double marker_height_m, double goal_height_m) {
  TrialEvaluation e;
  e.observer_px = compute_metrics(observer_px, px_options);
  // On the floor the pixel trace keeps its own stop flags; the radius is in metres now.
  e.observer_floor =
      mapper ? compute_metrics(to_floor(observer_px, *mapper, marker_height_m, goal_height_m),
                               MetricsOptions{px_options.sample_interval_s, 0.0})
             : TrialMetrics{};
  e.truth = compute_metrics(truth_m, m_options);
  e.observer_final_distance_mm =
      mapper && e.observer_floor.ok ? e.observer_floor.final_distance * 1000.0 : kNaN;
  e.truth_final_distance_mm = e.truth.ok ? e.truth.final_distance * 1000.0 : kNaN;
  return e;
}

MeanSd mean_sd(const std::vector<double>& values) {
  MeanSd r;
  double sum = 0.0;
  for (double v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++r.n;
    }
  if (r.n == 0) return MeanSd{kNaN, kNaN, 0};
  r.mean = sum / static_cast<double>(r.n);
  if (r.n < 2) return r;
  double ss = 0.0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - r.mean) * (v - r.mean);
  r.sd = std::sqrt(ss / static_cast<double>(r.n - 1));
  return r;
}

std::vector<int> histogram(const std::vector<double>& values, int bins, double lo, double hi) {
  if (bins <= 0 || !(hi > lo)) throw std::invalid_argument("histogram: need bins > 0 and hi > lo");
  std::vector<int> counts(static_cast<std::size_t>(bins), 0);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    const int b =
        std::clamp(static_cast<int>(std::floor((v - lo) / (hi - lo) * bins)), 0, bins - 1);
    ++counts[static_cast<std::size_t>(b)];
  }
  return counts;
}

}  // namespace coop::observer
