// The thesis's metrics of one trial, from its trace: once from the Observer's pixels (as the
// thesis did) and once from the physics' ground truth.
#pragma once

#include "coop/observer/calibration.hpp"
#include "coop/observer/marker_size.hpp"
#include "coop/sim/render/camera_model.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/trial/record.hpp"

namespace coop::trial {

/// The simulated camera's exact model as a calibration (what a perfect checkerboard run gives).
observer::CameraCalibration calibration_of(const sim::render::CameraModel& camera);

/// How large one of the scenario's box markers looks across the Observer's image, from the
/// camera's calibration: what the Observer needs to split two markers that merged in the image.
observer::MarkerSizeMap marker_size_map(const sim::Scenario& scenario,
                                        const sim::render::CameraModel& camera);

struct TrialMetrics {
  MetricSet observer;
  MetricSet truth;
};

/// The trace through coop::observer's metrics (sampled every experiment.metrics_sample_s):
/// completion time, PE, AD, CAD and final distance, from the Observer's pixels and from ground
/// truth. The Observer's final distance maps pixels to the floor through `camera` (the simulated
/// camera's exact model stands in for the checkerboard calibration), markers at the box's height
/// and the goal at its top. `reached_stop`: the last sample is where the stop condition held.
TrialMetrics compute_trial_metrics(const sim::Scenario& scenario,
                                   const sim::render::CameraModel& camera, const TrialTrace& trace,
                                   double completion_time_s, bool reached_stop);

}  // namespace coop::trial
