// A trial's media for people: the Observer video, the time-lapse picture and the last frame's
// overlay, each written beside `TrialOptions::media_stem` when asked for. Internal to coop_trial.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/observer/detector.hpp"
#include "coop/sim/render/scene_renderer.hpp"
#include "coop/sim/render/time_lapse.hpp"
#include "coop/trial/trial.hpp"

namespace coop::trial {

class MediaSink {
 public:
  /// Creates the media folder and, for a time-lapse, renders its background from `start` (the
  /// scene without box and robots). `renderer` may be null only when no media are asked for.
  MediaSink(const TrialOptions& options, double frame_rate_hz, sim::render::SceneRenderer* renderer,
            const sim::WorldSnapshot& start);
  MediaSink(const MediaSink&) = delete;
  MediaSink& operator=(const MediaSink&) = delete;

  /// Any media at all: the final frame must then be drawn whole.
  bool active() const { return active_; }
  /// The frame at `now_s` must be drawn whole (a video frame or a time-lapse frame is due).
  bool wants_frame(double now_s) const;
  /// An Observer frame at `now_s` and what the Observer detected in it.
  void add_frame(const cv::Mat& frame, const observer::Detections& detections, double now_s);
  /// The trial's final frame at `now_s`: the time-lapse's last picture, the overlay's frame.
  void add_final_frame(const cv::Mat& frame, const observer::Detections& detections, double now_s);
  /// Finishes every file; returns their paths. Throws std::runtime_error on a write failure.
  std::vector<std::string> close();

 private:
  bool timelapse_due(double now_s) const;

  std::string stem_;
  bool active_, video_on_, overlay_on_;
  double frame_rate_hz_, interval_s_;
  std::unique_ptr<sim::render::VideoRecorder> video_;
  std::unique_ptr<sim::render::TimeLapse> timelapse_;
  double next_timelapse_s_ = 0.0;
  cv::Mat overlay_frame_;
  observer::Detections overlay_detections_;
};

}  // namespace coop::trial
