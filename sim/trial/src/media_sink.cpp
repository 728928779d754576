#include "media_sink.hpp"

#include <filesystem>
#include <stdexcept>

namespace coop::trial {

MediaSink::MediaSink(const TrialOptions& options, double frame_rate_hz,
                     sim::render::SceneRenderer* renderer, const sim::WorldSnapshot& start)
    : stem_(options.media_stem),
      active_(!options.media_stem.empty()),
      video_on_(active_ && options.video),
      overlay_on_(active_ && options.overlay),
      frame_rate_hz_(frame_rate_hz),
      interval_s_(options.timelapse_interval_s) {
  if (!active_) return;
  if (video_on_ || overlay_on_ || options.timelapse) sim::render::load_media();
  std::filesystem::create_directories(std::filesystem::path(options.media_stem).parent_path());
  if (!options.timelapse) return;
  timelapse_ = std::make_unique<sim::render::TimeLapse>();
  sim::render::OverheadOptions background;
  background.draw_box = background.draw_robots = background.noise = false;
  timelapse_->set_background(renderer->render_overhead(start, background));
}

bool MediaSink::timelapse_due(double now_s) const {
  return timelapse_ && now_s + 1e-9 >= next_timelapse_s_;
}

bool MediaSink::wants_frame(double now_s) const {
  return active_ && (video_on_ || timelapse_due(now_s));
}

void MediaSink::add_frame(const cv::Mat& frame, const observer::Detections& detections,
                          double now_s) {
  if (video_on_) {
    if (!video_)
      video_ = std::make_unique<sim::render::VideoRecorder>(stem_ + "_video.avi", frame_rate_hz_,
                                                            frame.size());
    video_->write(overlay_on_ ? observer::draw_overlay(frame, detections) : frame);
  }
  if (timelapse_due(now_s)) {
    timelapse_->add(frame, now_s);
    next_timelapse_s_ += interval_s_;
  }
}

void MediaSink::add_final_frame(const cv::Mat& frame, const observer::Detections& detections,
                                double now_s) {
  if (timelapse_) timelapse_->add(frame, now_s);
  if (overlay_on_) {
    overlay_frame_ = frame.clone();
    overlay_detections_ = detections;
  }
}

std::vector<std::string> MediaSink::close() {
  std::vector<std::string> files;
  if (video_) {
    video_->close();
    files.push_back(stem_ + "_video.avi");
  }
  if (timelapse_) {
    timelapse_->write_png(stem_ + "_timelapse.png");
    files.push_back(stem_ + "_timelapse.png");
  }
  if (overlay_on_) {
    const std::string path = stem_ + "_overlay.png";
    if (!sim::render::write_image(path,
                                  observer::draw_overlay(overlay_frame_, overlay_detections_)))
      throw std::runtime_error(path + ": cannot write");
    files.push_back(path);
  }
  return files;
}

}  // namespace coop::trial
