// The module itself: coop_media.so, the only code linking OpenCV's imgcodecs and videoio.
#include "media_module.hpp"

#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

namespace {

bool write_image(const char* path, const cv::Mat& image) {
  return cv::imwrite(path, image);
}

void* open_video(const char* path, const char* fourcc, double fps, cv::Size size) {
  const std::string f(fourcc);
  const int code = cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]);
  auto* writer = new cv::VideoWriter;
  writer->open(path, cv::CAP_ANY, code, fps, size, true);
  // OpenCV's built-in Motion-JPEG writer, when no backend (FFmpeg) took the file.
  if (!writer->isOpened() && f == "MJPG")
    writer->open(path, cv::CAP_OPENCV_MJPEG, code, fps, size, true);
  if (writer->isOpened()) return writer;
  delete writer;
  return nullptr;
}

void write_video(void* video, const cv::Mat& bgr) {
  static_cast<cv::VideoWriter*>(video)->write(bgr);
}

void close_video(void* video) {
  auto* writer = static_cast<cv::VideoWriter*>(video);
  writer->release();
  delete writer;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const coop::sim::render::MediaModule*
COOP_MEDIA_ENTRY() {
  static const coop::sim::render::MediaModule module{write_image, open_video, write_video,
                                                     close_video};
  return &module;
}
