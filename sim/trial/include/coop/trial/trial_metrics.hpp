// The thesis's metrics of one trial, from its trace: once from the Observer's pixels (as the
// thesis did) and once from the physics' ground truth.
#pragma once

#include "coop/sim/render/camera_model.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/trial/record.hpp"

namespace coop::trial {

struct TrialMetrics {
  MetricSet observer;
  MetricSet truth;
};

/// Samples the trace every experiment.metrics_sample_s (plus its last sample) and computes
/// completion time, PE, AD, CAD and final distance. The Observer's final distance maps pixels to
/// the floor through `camera` (the simulated camera's exact model stands in for the
/// checkerboard calibration), the markers at the box's height and the goal at its top.
TrialMetrics compute_trial_metrics(const sim::Scenario& scenario,
                                   const sim::render::CameraModel& camera, const TrialTrace& trace,
                                   double completion_time_s);

}  // namespace coop::trial
