// Frames for coop-observe: a V4L2 camera, a video file or a folder of images.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace coop::observe {

class FrameSource {
 public:
  /// "/dev/videoN" or a bare number: a camera; a directory: its images in name order; anything
  /// else: a video file. Throws std::runtime_error naming the source if it cannot be read.
  /// `fps` gives image folders their frame times.
  static std::unique_ptr<FrameSource> open(const std::string& spec, double fps);
  virtual ~FrameSource() = default;
  /// The next BGR frame and its time (seconds since the first frame); false at the end.
  virtual bool next(cv::Mat& bgr, double& t_s) = 0;
  virtual std::string describe() const = 0;
};

}  // namespace coop::observe
