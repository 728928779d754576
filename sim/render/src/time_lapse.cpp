#include <algorithm>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "coop/sim/render/time_lapse.hpp"

namespace coop::sim::render {

TimeLapse::TimeLapse(const TimeLapseOptions& options) : options_(options) {
  options_.max_frames = std::max(2, options_.max_frames);
}

void TimeLapse::set_background(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  if (added_ > 0) throw std::logic_error("TimeLapse: set the background before adding frames");
  background_ = bgr.clone();
}

cv::Mat TimeLapse::moving_mask(const cv::Mat& frame, const cv::Mat& background) const {
  cv::Mat diff, mask;
  cv::absdiff(frame, background, diff);
  cv::transform(diff, diff, cv::Matx13f(1.0f, 1.0f, 1.0f));  // |ΔB| + |ΔG| + |ΔR|, saturated
  mask = diff > std::min(options_.threshold, 254.0);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);  // drop isolated noise pixels
  cv::dilate(mask, mask, kernel);                        // keep the objects' soft edges
  return mask;
}

TimeLapse::Kept TimeLapse::keep(const cv::Mat& frame) const {
  if (background_.empty())
    return {frame.clone(), cv::Mat(), cv::Rect(0, 0, frame.cols, frame.rows)};
  if (frame.size() != background_.size())
    throw std::invalid_argument("TimeLapse: background size differs from the frames");
  // The moving objects are a few per cent of a 1920×1080 frame: keep only their bounding box.
  const cv::Mat mask = moving_mask(frame, background_);
  const cv::Rect rect = cv::boundingRect(mask);
  return {frame(rect).clone(), mask(rect).clone(), rect};
}

void TimeLapse::add(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  if (added_ > 0 && bgr.size() != size_)
    throw std::invalid_argument("TimeLapse: frame size differs from the first frame");
  size_ = bgr.size();
  if (added_++ % stride_ != 0) return;
  frames_.push_back(keep(bgr));
  if (static_cast<int>(frames_.size()) > options_.max_frames) {
    // Keep frames 0, 2, 4, ...: the interval doubles, the spacing stays regular.
    std::vector<Kept> kept;
    for (std::size_t i = 0; i < frames_.size(); i += 2) kept.push_back(frames_[i]);
    frames_.swap(kept);
    stride_ *= 2;
  }
}

std::size_t TimeLapse::kept_bytes() const {
  std::size_t bytes = 0;
  for (const Kept& f : frames_) bytes += f.pixels.total() * f.pixels.elemSize();
  return bytes;
}

cv::Mat TimeLapse::median_background() const {
  const cv::Mat& first = frames_.front().pixels;
  cv::Mat out(first.size(), CV_8UC3);
  const std::size_t n = frames_.size();
  std::vector<const std::uint8_t*> rows(n);
  std::vector<std::uint8_t> values(n);
  const int width = first.cols * 3;
  for (int y = 0; y < first.rows; ++y) {
    for (std::size_t k = 0; k < n; ++k) rows[k] = frames_[k].pixels.ptr<std::uint8_t>(y);
    std::uint8_t* dst = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      for (std::size_t k = 0; k < n; ++k) values[k] = rows[k][x];
      std::nth_element(values.begin(), values.begin() + n / 2, values.end());
      dst[x] = values[n / 2];
    }
  }
  return out;
}

cv::Mat TimeLapse::compose() const {
  if (frames_.empty()) throw std::logic_error("TimeLapse: no frames to compose");
  const cv::Mat background = background_.empty() ? median_background() : background_;
  cv::Mat result;
  background.convertTo(result, CV_32FC3);
  const std::size_t n = frames_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Kept& f = frames_[k];
    if (f.rect.empty()) continue;  // nothing moved in this frame
    const cv::Mat mask = f.mask.empty() ? moving_mask(f.pixels, background) : f.mask;
    const double alpha = n == 1 ? 1.0
                                : options_.first_alpha + (1.0 - options_.first_alpha) *
                                                             static_cast<double>(k) / (n - 1);
    cv::Mat roi = result(f.rect), frame, blended;
    f.pixels.convertTo(frame, CV_32FC3);
    cv::addWeighted(roi, 1.0 - alpha, frame, alpha, 0.0, blended);
    blended.copyTo(roi, mask);
  }
  cv::Mat out;
  result.convertTo(out, CV_8UC3);
  return out;
}

void TimeLapse::write_png(const std::string& path) const {
  if (!cv::imwrite(path, compose())) throw std::runtime_error("TimeLapse: cannot write " + path);
}

}  // namespace coop::sim::render
