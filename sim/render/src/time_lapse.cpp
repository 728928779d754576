#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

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

TimeLapse::Kept TimeLapse::keep(const cv::Mat& frame, double time_s) const {
  if (background_.empty())
    return {frame.clone(), cv::Mat(), cv::Rect(0, 0, frame.cols, frame.rows), time_s};
  if (frame.size() != background_.size())
    throw std::invalid_argument("TimeLapse: background size differs from the frames");
  // The moving objects are a few per cent of a 1920×1080 frame: keep only their bounding box.
  const cv::Mat mask = moving_mask(frame, background_);
  const cv::Rect rect = cv::boundingRect(mask);
  return {frame(rect).clone(), mask(rect).clone(), rect, time_s};
}

void TimeLapse::add(const cv::Mat& bgr, double time_s) {
  CV_Assert(bgr.type() == CV_8UC3);
  if (added_ > 0 && bgr.size() != size_)
    throw std::invalid_argument("TimeLapse: frame size differs from the first frame");
  size_ = bgr.size();
  if (added_++ % stride_ != 0) return;
  frames_.push_back(keep(bgr, time_s));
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
  if (options_.stamps) draw_stamps(out, background);
  return out;
}

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string seconds_text(double t, double step_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, step_s >= 1.0 ? "%.0f s" : "%.1f s", t);
  return buf;
}

// Dark text with a light halo: readable on the grey floor and on the coloured robots alike.
void halo_text(cv::Mat& img, const std::string& text, cv::Point at, double scale, int thick) {
  cv::putText(img, text, at, kFont, scale, cv::Scalar(255, 255, 255), thick + 3, cv::LINE_AA);
  cv::putText(img, text, at, kFont, scale, cv::Scalar(20, 20, 20), thick, cv::LINE_AA);
}

}  // namespace

void TimeLapse::draw_stamps(cv::Mat& out, const cv::Mat& background) const {
  std::vector<std::size_t> timed;
  for (std::size_t k = 0; k < frames_.size(); ++k)
    if (std::isfinite(frames_[k].time_s) && !frames_[k].rect.empty()) timed.push_back(k);
  if (timed.empty()) return;
  const double scale = std::max(0.35, 0.55 * out.rows / 1080.0);
  const int thick = out.rows >= 720 ? 2 : 1;
  const double step_s =
      timed.size() > 1 ? frames_[timed[1]].time_s - frames_[timed[0]].time_s : 1.0;
  // Latest first, so the final pose is always labelled; an earlier label that would overlap a
  // drawn one is left out (ghosts a few seconds apart overlap on a slow push).
  std::vector<cv::Rect> drawn;
  for (auto it = timed.rbegin(); it != timed.rend(); ++it) {
    const Kept& f = frames_[*it];
    const cv::Mat mask = f.mask.empty() ? moving_mask(f.pixels, background) : f.mask;
    const cv::Moments m = cv::moments(mask, true);
    if (m.m00 <= 0) continue;
    const std::string text = seconds_text(f.time_s, step_s);
    int base = 0;
    const cv::Size size = cv::getTextSize(text, kFont, scale, thick, &base);
    const cv::Point centre(f.rect.x + static_cast<int>(m.m10 / m.m00),
                           f.rect.y + static_cast<int>(m.m01 / m.m00));
    const cv::Rect box(centre.x - size.width / 2, centre.y - size.height / 2, size.width,
                       size.height + base);
    if (std::any_of(drawn.begin(), drawn.end(),
                    [&](const cv::Rect& r) { return (r & box).area() > 0; }))
      continue;
    drawn.push_back(box);
    halo_text(out, text, cv::Point(box.x, box.y + size.height), scale, thick);
  }
  // The key: what the ghosts and the numbers mean.
  const std::vector<std::string> lines = {
      "time-lapse, " + std::to_string(timed.size()) + " exposures every " +
          seconds_text(step_s, step_s) + " (" +
          seconds_text(frames_[timed.front()].time_s, step_s) + " to " +
          seconds_text(frames_[timed.back()].time_s, step_s) + ")",
      "faint = earlier, solid = last exposure", "labels: simulated time at the exposure"};
  const double key_scale = scale * 0.9;
  int width = 0, height = 0, base = 0;
  for (const std::string& l : lines) {
    const cv::Size s = cv::getTextSize(l, kFont, key_scale, 1, &base);
    width = std::max(width, s.width);
    height = std::max(height, s.height + base);
  }
  const int pad = std::max(4, height / 3);
  const cv::Rect panel(pad, pad, width + 2 * pad,
                       static_cast<int>(lines.size()) * (height + pad) + pad);
  cv::Mat roi = out(panel & cv::Rect(0, 0, out.cols, out.rows));
  cv::addWeighted(roi, 0.25, cv::Mat(roi.size(), roi.type(), cv::Scalar(255, 255, 255)), 0.75, 0.0,
                  roi);
  cv::rectangle(out, panel, cv::Scalar(60, 60, 60), 1);
  for (std::size_t i = 0; i < lines.size(); ++i)
    cv::putText(out, lines[i],
                cv::Point(2 * pad, pad + static_cast<int>(i + 1) * (height + pad) - base), kFont,
                key_scale, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
}

void TimeLapse::write_png(const std::string& path) const {
  if (!write_image(path, compose())) throw std::runtime_error("TimeLapse: cannot write " + path);
}

}  // namespace coop::sim::render
