#include <stdexcept>

#include "coop/sim/render/time_lapse.hpp"

namespace coop::sim::render {

VideoRecorder::VideoRecorder(const std::string& path, double fps, cv::Size frame_size,
                             const std::string& fourcc)
    : size_(frame_size) {
  if (fourcc.size() != 4) throw std::invalid_argument("VideoRecorder: fourcc must be 4 characters");
  const int code = cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]);
  writer_.open(path, cv::CAP_ANY, code, fps, frame_size, true);
  if (!writer_.isOpened() && fourcc == "MJPG")
    writer_.open(path, cv::CAP_OPENCV_MJPEG, code, fps, frame_size, true);
  if (!writer_.isOpened())
    throw std::runtime_error("VideoRecorder: cannot open " + path + " for " + fourcc + " video");
}

VideoRecorder::~VideoRecorder() {
  close();
}

void VideoRecorder::write(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.size() != size_)
    throw std::invalid_argument("VideoRecorder: frame is not BGR 8UC3 of the recorder's size");
  if (!writer_.isOpened()) throw std::logic_error("VideoRecorder: already closed");
  writer_.write(bgr);
  ++frames_;
}

void VideoRecorder::close() {
  if (writer_.isOpened()) writer_.release();
}

}  // namespace coop::sim::render
