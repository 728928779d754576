#include "source.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace coop::observe {
namespace {

namespace fs = std::filesystem;

bool all_digits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

class FolderSource final : public FrameSource {
 public:
  FolderSource(const std::string& dir, double fps) : dir_(dir), fps_(fps) {
    for (const auto& e : fs::directory_iterator(dir)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (e.is_regular_file() &&
          (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp"))
        files_.push_back(e.path().string());
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw std::runtime_error(dir + ": no .png/.jpg/.bmp images in the folder");
  }
  bool next(cv::Mat& bgr, double& t_s) override {
    if (index_ >= files_.size()) return false;
    const std::string& f = files_[index_];
    bgr = cv::imread(f, cv::IMREAD_COLOR);
    if (bgr.empty()) throw std::runtime_error(f + ": cannot read the image");
    t_s = static_cast<double>(index_) / fps_;
    ++index_;
    return true;
  }
  std::string describe() const override {
    return dir_ + " (" + std::to_string(files_.size()) + " images)";
  }

 private:
  std::string dir_;
  double fps_;
  std::vector<std::string> files_;
  std::size_t index_ = 0;
};

class CaptureSource final : public FrameSource {
 public:
  CaptureSource(const std::string& spec, bool camera) : spec_(spec), camera_(camera) {
    if (camera) {
      const std::string digits = spec.rfind("/dev/video", 0) == 0 ? spec.substr(10) : spec;
      const bool opened = all_digits(digits) ? cap_.open(std::stoi(digits), cv::CAP_V4L2)
                                             : cap_.open(spec, cv::CAP_V4L2);
      if (!opened) throw std::runtime_error(spec + ": cannot open the camera (V4L2)");
    } else {
      if (!fs::exists(spec)) throw std::runtime_error(spec + ": no such file or directory");
      if (!cap_.open(spec)) throw std::runtime_error(spec + ": cannot open as a video file");
    }
  }
  bool next(cv::Mat& bgr, double& t_s) override {
    if (!cap_.read(bgr) || bgr.empty()) {
      if (frames_ == 0) throw std::runtime_error(spec_ + ": no frame could be read");
      return false;
    }
    const auto now = std::chrono::steady_clock::now();
    if (frames_ == 0) start_ = now;
    ++frames_;
    if (camera_) {
      t_s = std::chrono::duration<double>(now - start_).count();
    } else {
      t_s = cap_.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
    }
    if (bgr.type() == CV_8UC1) cv::cvtColor(bgr, bgr, cv::COLOR_GRAY2BGR);
    return true;
  }
  std::string describe() const override { return spec_ + (camera_ ? " (camera)" : " (video)"); }

 private:
  std::string spec_;
  bool camera_;
  cv::VideoCapture cap_;
  std::chrono::steady_clock::time_point start_;
  long frames_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> FrameSource::open(const std::string& spec, double fps) {
  if (spec.rfind("/dev/video", 0) == 0 || all_digits(spec))
    return std::make_unique<CaptureSource>(spec, true);
  if (fs::is_directory(spec)) return std::make_unique<FolderSource>(spec, fps);
  return std::make_unique<CaptureSource>(spec, false);
}

}  // namespace coop::observe
