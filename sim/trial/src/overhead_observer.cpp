#include "overhead_observer.hpp"

#include "coop/trial/lazy_source.hpp"
#include "coop/trial/trial_metrics.hpp"
#include "loop_parts.hpp"

namespace coop::trial {

OverheadObserver::OverheadObserver(const sim::Scenario& sc, sim::render::SceneRenderer* renderer,
                                   std::uint64_t render_seed)
    : sc_(sc),
      renderer_(renderer),
      camera_(sim::render::overhead_camera_model(sc.overhead)),
      detector_(sc.observer) {
  if (sc.experiment.observer.mode == sim::SensingMode::kProjected)
    projected_ = std::make_unique<sim::projected::ProjectedObserver>(
        sc, camera_, [this] { return marker_size_map(sc_, camera_); }, render_seed);
  else
    detector_.set_marker_sizes(marker_size_map(sc, camera_));
}

observer::Detections OverheadObserver::detect(const sim::WorldSnapshot& snap, std::uint32_t seq,
                                              bool whole, cv::Mat& frame, LoopTimes& times) {
  if (projected_) {
    {
      ScopedTimer render(times.overhead_render_s);
      if (whole) renderer_->render_overhead(snap, frame);
    }
    ScopedTimer detect(times.detect_s);
    return projected_->detect(snap, seq, snap.time_s);
  }
  // Noise only where the detector reads (the same pixels as a whole noisy frame there).
  const sim::render::LazyOverheadFrame* lazy = nullptr;
  {
    ScopedTimer render(times.overhead_render_s);
    lazy = &renderer_->render_overhead_lazy(snap);
    if (whole) lazy->whole(frame);
  }
  ScopedTimer detect(times.detect_s);
  LazySource source(*lazy, lazy_state_);
  return detector_.detect(source, seq, snap.time_s);
}

observer::Detections OverheadObserver::detect_final(const sim::WorldSnapshot& snap,
                                                    std::uint32_t seq, bool whole, cv::Mat& frame) {
  if (projected_) {
    if (whole) renderer_->render_overhead(snap, frame);
    return projected_->detect(snap, seq, snap.time_s);
  }
  renderer_->render_overhead(snap, frame);
  return detector_.detect(frame, seq, snap.time_s);
}

}  // namespace coop::trial
