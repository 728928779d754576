#include <stdexcept>

#include "coop/sim/render/time_lapse.hpp"
#include "media_module.hpp"

namespace coop::sim::render {

bool write_image(const std::string& path, const cv::Mat& image) {
  return media_module().write_image(path.c_str(), image);
}

void load_media() {
  media_module();
}

VideoRecorder::VideoRecorder(const std::string& path, double fps, cv::Size frame_size,
                             const std::string& fourcc)
    : size_(frame_size) {
  if (fourcc.size() != 4) throw std::invalid_argument("VideoRecorder: fourcc must be 4 characters");
  video_ = media_module().open_video(path.c_str(), fourcc.c_str(), fps, frame_size);
  if (video_ == nullptr)
    throw std::runtime_error("VideoRecorder: cannot open " + path + " for " + fourcc + " video");
}

VideoRecorder::~VideoRecorder() {
  close();
}

void VideoRecorder::write(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.size() != size_)
    throw std::invalid_argument("VideoRecorder: frame is not BGR 8UC3 of the recorder's size");
  if (video_ == nullptr) throw std::logic_error("VideoRecorder: already closed");
  media_module().write_video(video_, bgr);
  ++frames_;
}

void VideoRecorder::close() {
  if (video_ == nullptr) return;
  media_module().close_video(video_);
  video_ = nullptr;
}

}  // namespace coop::sim::render
