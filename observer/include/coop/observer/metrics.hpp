// The thesis's per-trial metrics (docs/observer.md, "Metrics"), from a trace of marker and goal
// positions. One code path for every unit: feed it the Observer's pixels (as the thesis did), the
// same trace mapped to floor metres, or the physics' ground truth in metres, and compare.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/observer/detector.hpp"
#include "coop/observer/floor_mapper.hpp"

namespace coop::observer {

/// Where things were at one instant, in one unit throughout (pixels or metres).
struct TraceSample {
  double t_s = 0.0;  ///< time since the trial started, seconds
  cv::Point2d marker_a, marker_b, goal;
  bool a_valid = false, b_valid = false, goal_valid = false;
  /// The box centroid if known directly (ground truth); else the midpoint of the markers.
  std::optional<cv::Point2d> centroid;
  /// The trial's stop condition held here (e.g. the box touches the goal): the path ends.
  bool stop = false;

  bool markers_valid() const { return a_valid && b_valid; }
  cv::Point2d box_centroid() const { return centroid ? *centroid : (marker_a + marker_b) * 0.5; }
};

struct MetricsOptions {
  /// The box path is sampled at this interval (thesis: "regular intervals"); <= 0: every sample.
  double sample_interval_s = 1.0;
  /// The path also ends when the box centroid comes this close to the goal, in trace units
  /// (e.g. 160 px for Exp B); 0: only a sample's `stop` ends it.
  double goal_radius = 0.0;
};

struct TrialMetrics {
  bool ok = false;                 ///< at least one sample with both markers
  bool reached_goal = false;       ///< a stop sample or the goal radius was reached
  double completion_time_s = 0.0;  ///< trial start to the stop (or to the last sample)
  double d_optimal = 0.0;  ///< start centroid to the goal region's edge (see docs), trace units
  double d_actual = 0.0;   ///< sampled centroid path length up to the stop, trace units
  double path_efficiency = 0.0;           ///< d_optimal / d_actual (NaN if the box never moved)
  double angular_displacement_deg = 0.0;  ///< marker axis, start against end
  double cumulative_angular_displacement_deg = 0.0;  ///< sum over consecutive path samples
  double final_distance = 0.0;    ///< centroid to goal at the end, trace units (NaN: no goal)
  std::vector<cv::Point2d> path;  ///< the sampled box-centroid path
  std::vector<double> path_t_s;   ///< its times
};

/// The trial's metrics. Marker identity is first made consistent over the whole trace
/// (keep_marker_identity), so an A/B swap in the Observer's labels does not count as a turn.
TrialMetrics compute_metrics(const std::vector<TraceSample>& trace, const MetricsOptions& options);

/// Swaps A and B where that keeps each marker nearest to where it was in the previous sample
/// with both markers seen (minimum total displacement of the pair).
std::vector<TraceSample> keep_marker_identity(std::vector<TraceSample> trace);

/// Angle between the marker axes p − q of two samples, degrees in [0, 180].
double axis_angle_deg(const TraceSample& from, const TraceSample& to);

/// One Observer frame as a trace sample, pixels.
TraceSample trace_sample(const Detections& d, double t_s, bool stop = false);

/// A pixel trace mapped to floor metres: markers on the plane z = marker_height_m (box top for
/// top patches), the goal on z = goal_height_m. A point whose ray misses the plane is invalid.
std::vector<TraceSample> to_floor(const std::vector<TraceSample>& pixels, const FloorMapper& mapper,
                                  double marker_height_m, double goal_height_m);

/// The Observer's figures beside the ground truth's, same functions.
struct TrialEvaluation {
  TrialMetrics observer_px;                 ///< PE, AD, CAD in pixels, as the thesis
  TrialMetrics observer_floor;              ///< the Observer's trace mapped to the floor, metres
  TrialMetrics truth;                       ///< physics ground truth, metres
  double observer_final_distance_mm = 0.0;  ///< NaN without a mapper or a goal
  double truth_final_distance_mm = 0.0;
};

/// Evaluates one trial. `mapper` may be null (no calibration: floor figures are NaN).
TrialEvaluation evaluate_trial(const std::vector<TraceSample>& observer_px,
                               const std::vector<TraceSample>& truth_m, const FloorMapper* mapper,
                               const MetricsOptions& px_options, const MetricsOptions& m_options,
                               double marker_height_m, double goal_height_m);

/// Mean and sample standard deviation (n − 1) of the finite values; sd 0 for one value.
struct MeanSd {
  double mean = 0.0, sd = 0.0;
  std::size_t n = 0;
};
MeanSd mean_sd(const std::vector<double>& values);

/// Counts of the finite values in `bins` equal bins over [lo, hi] (values outside are clamped
/// into the end bins: the thesis's 8-bin final-distance histograms).
std::vector<int> histogram(const std::vector<double>& values, int bins, double lo, double hi);

}  // namespace coop::observer
