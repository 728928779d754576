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
  background_ = bgr.clone();
}

void TimeLapse::add(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  if (!frames_.empty() && bgr.size() != frames_.front().size())
    throw std::invalid_argument("TimeLapse: frame size differs from the first frame");
  if (added_++ % stride_ != 0) return;
  frames_.push_back(bgr.clone());
  if (static_cast<int>(frames_.size()) > options_.max_frames) {
    // Keep frames 0, 2, 4, ...: the interval doubles, the spacing stays regular.
    std::vector<cv::Mat> kept;
    for (std::size_t i = 0; i < frames_.size(); i += 2) kept.push_back(frames_[i]);
    frames_.swap(kept);
    stride_ *= 2;
  }
}

cv::Mat TimeLapse::median_background() const {
  const cv::Mat& first = frames_.front();
  cv::Mat out(first.size(), CV_8UC3);
  const std::size_t n = frames_.size();
  std::vector<const std::uint8_t*> rows(n);
  std::vector<std::uint8_t> values(n);
  const int width = first.cols * 3;
  for (int y = 0; y < first.rows; ++y) {
    for (std::size_t k = 0; k < n; ++k) rows[k] = frames_[k].ptr<std::uint8_t>(y);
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
  if (background.size() != frames_.front().size())
    throw std::invalid_argument("TimeLapse: background size differs from the frames");
  cv::Mat result;
  background.convertTo(result, CV_32FC3);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  const std::size_t n = frames_.size();
  for (std::size_t k = 0; k < n; ++k) {
    cv::Mat diff, mask;
    cv::absdiff(frames_[k], background, diff);
    cv::transform(diff, diff, cv::Matx13f(1.0f, 1.0f, 1.0f));  // |ΔB| + |ΔG| + |ΔR|, saturated
    mask = diff > std::min(options_.threshold, 254.0);
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);  // drop isolated noise pixels
    cv::dilate(mask, mask, kernel);                        // keep the objects' soft edges
    const double alpha = n == 1 ? 1.0
                                : options_.first_alpha + (1.0 - options_.first_alpha) *
                                                             static_cast<double>(k) / (n - 1);
    cv::Mat frame, blended;
    frames_[k].convertTo(frame, CV_32FC3);
    cv::addWeighted(result, 1.0 - alpha, frame, alpha, 0.0, blended);
    blended.copyTo(result, mask);
  }
  cv::Mat out;
  result.convertTo(out, CV_8UC3);
  return out;
}

void TimeLapse::write_png(const std::string& path) const {
  if (!cv::imwrite(path, compose())) throw std::runtime_error("TimeLapse: cannot write " + path);
}

}  // namespace coop::sim::render
