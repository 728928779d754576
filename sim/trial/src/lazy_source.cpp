#include "coop/trial/lazy_source.hpp"

namespace coop::trial {

bool LazySource::half_classes(const observer::Detector& detector, std::vector<cv::Mat>& bits,
                              std::vector<cv::Rect>& extents) {
  if (!frame_.lazy_noise()) return false;
  if (!noisy_) noisy_.emplace(detector, frame_.noise_up(), frame_.noise_down());
  const observer::NoisyClasses& noisy = *noisy_;
  auto marks = [&noisy](const std::uint8_t* bgr) { return noisy.may_be_classified(bgr); };
  if (!frame_.half_candidates(&noisy, marks, at_, values_)) return false;
  bits.resize(static_cast<std::size_t>(detector.class_groups()));
  for (cv::Mat& b : bits) {
    b.create(frame_.half_size(), CV_8UC1);
    b.setTo(cv::Scalar::all(0));
  }
  extents.assign(detector.classes().size(), cv::Rect());
  if (at_.empty()) return true;
  detector.classify_bgr(values_, classes_);
  for (std::size_t g = 0; g < bits.size(); ++g) {
    const std::uint8_t* c = classes_[g].ptr<std::uint8_t>(0);
    for (std::size_t i = 0; i < at_.size(); ++i) {
      if (!c[i]) continue;
      bits[g].at<std::uint8_t>(at_[i]) = c[i];
      for (std::size_t k = 8 * g; k < std::min(extents.size(), 8 * g + 8); ++k)
        if (c[i] & (1u << (k % 8))) extents[k] |= cv::Rect(at_[i], cv::Size(1, 1));
    }
  }
  return true;
}

}  // namespace coop::trial
