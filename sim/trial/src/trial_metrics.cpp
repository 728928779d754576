#include "coop/trial/trial_metrics.hpp"

#include <cmath>
#include <vector>

#include "coop/observer/floor_mapper.hpp"
#include "coop/observer/metrics.hpp"

namespace coop::trial {

observer::CameraCalibration calibration_of(const sim::render::CameraModel& cam) {
  observer::CameraCalibration cal;
  cal.image_size = cv::Size(cam.width_px, cam.height_px);
  cal.camera_matrix = cam.K;
  for (int i = 0; i < 5; ++i) cal.distortion[i] = cam.dist.at<double>(0, i);
  cal.has_floor = true;
  cal.rvec = cam.rvec;
  cal.tvec = cam.tvec;
  return cal;
}

observer::MarkerSizeMap marker_size_map(const sim::Scenario& sc,
                                        const sim::render::CameraModel& camera) {
  const sim::MarkerConfig& mk = sc.box.markers;
  // The cube that holds one marker: a cube marker itself, or a patch on the top and the side.
  const double centre_m =
      mk.kind == sim::MarkerKind::kCube ? mk.size_m / 2 : sc.box.height_m - mk.size_m / 2;
  return observer::build_marker_size_map(observer::FloorMapper(calibration_of(camera)),
                                         cv::Size(camera.width_px, camera.height_px), mk.size_m,
                                         centre_m);
}

namespace {

cv::Point2d pt(const PixelPoint& p) {
  return cv::Point2d(p.x_px, p.y_px);
}
cv::Point2d pt(const sim::Vec2& v) {
  return cv::Point2d(v.x, v.y);
}

MetricSet from(const observer::TrialMetrics& m, double final_mm, double completion_time_s) {
  MetricSet out;
  out.completion_time_s = completion_time_s;
  if (!m.ok) return out;
  out.path_efficiency = m.path_efficiency;
  out.angular_displacement_deg = m.angular_displacement_deg;
  out.cumulative_ad_deg = m.cumulative_angular_displacement_deg;
  out.final_distance_mm = final_mm;
  return out;
}

}  // namespace

TrialMetrics compute_trial_metrics(const sim::Scenario& sc, const sim::render::CameraModel& camera,
                                   const TrialTrace& trace, double completion_time_s,
                                   bool reached_stop) {
  std::vector<observer::TraceSample> px, truth;
  for (std::size_t i = 0; i < trace.samples.size(); ++i) {
    const TraceSample& s = trace.samples[i];
    const bool stop = reached_stop && i + 1 == trace.samples.size();
    observer::TraceSample o;
    o.t_s = s.time_s;
    o.marker_a = pt(s.marker_a);
    o.marker_b = pt(s.marker_b);
    o.goal = pt(s.goal);
    o.a_valid = s.marker_a.valid;
    o.b_valid = s.marker_b.valid;
    o.goal_valid = s.goal.valid;
    o.stop = stop;
    px.push_back(o);
    observer::TraceSample t;
    t.t_s = s.time_s;
    t.marker_a = pt(s.markers[0]);
    t.marker_b = pt(s.markers[1]);
    t.goal = pt(s.goal_truth);
    t.a_valid = t.b_valid = t.goal_valid = true;
    t.centroid = cv::Point2d(s.box.x, s.box.y);
    t.stop = stop;
    truth.push_back(t);
  }
  observer::MetricsOptions px_opt, m_opt;
  px_opt.sample_interval_s = m_opt.sample_interval_s = sc.experiment.metrics_sample_s;
  if (sc.experiment.stop.kind == sim::StopKind::kCentroidWithinPx)
    px_opt.goal_radius = sc.experiment.stop.within_px;
  const observer::FloorMapper mapper(calibration_of(camera));
  const observer::TrialEvaluation e = observer::evaluate_trial(px, truth, &mapper, px_opt, m_opt,
                                                               sc.box.height_m, sc.goal.height_m);
  TrialMetrics m;
  m.observer = from(e.observer_px, e.observer_final_distance_mm, completion_time_s);
  m.truth = from(e.truth, e.truth_final_distance_mm, completion_time_s);
  return m;
}

}  // namespace coop::trial
