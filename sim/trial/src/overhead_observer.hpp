// The trial's Observer camera: rendered pixels through the real detector, or the projected
// geometry (observer.mode: projected). Internal to coop_trial.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "coop/observer/detector.hpp"
#include "coop/sim/projected/projected_sensing.hpp"
#include "coop/sim/render/camera_model.hpp"
#include "coop/sim/render/scene_renderer.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/trial/lazy_source.hpp"
#include "coop/trial/trial.hpp"

namespace coop::trial {

class OverheadObserver {
 public:
  /// `renderer` may be null in projected mode when nothing is drawn. `placed` and `renderer`
  /// must outlive this.
  OverheadObserver(const sim::Scenario& placed, sim::render::SceneRenderer* renderer,
                   std::uint64_t render_seed);
  OverheadObserver(const OverheadObserver&) = delete;
  OverheadObserver& operator=(const OverheadObserver&) = delete;

  const sim::render::CameraModel& camera() const { return camera_; }

  /// A frame of the loop; `frame` is drawn whole only when `whole` (media), and the host
  /// seconds go to `times`' overhead_render_s and detect_s.
  observer::Detections detect(const sim::WorldSnapshot& snapshot, std::uint32_t seq, bool whole,
                              cv::Mat& frame, LoopTimes& times);
  /// The trial's last frame: pixel mode draws and detects it whole; projected mode draws
  /// `frame` only when `whole`.
  observer::Detections detect_final(const sim::WorldSnapshot& snapshot, std::uint32_t seq,
                                    bool whole, cv::Mat& frame);

 private:
  const sim::Scenario& sc_;
  sim::render::SceneRenderer* renderer_;
  sim::render::CameraModel camera_;
  observer::Detector detector_;
  LazyState lazy_state_;  // the detector's noise bound and scratch, between frames
  std::unique_ptr<sim::projected::ProjectedObserver> projected_;
};

}  // namespace coop::trial
