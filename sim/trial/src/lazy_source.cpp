#include "coop/trial/lazy_source.hpp"

#include <algorithm>

namespace coop::trial {
namespace {

// Zeroes `bits` where the last frame may have set them: its classes' extents (the detector
// keeps bits and extents between frames), or everywhere when they do not fit this frame.
void clear_bits(std::vector<cv::Mat>& bits, const std::vector<cv::Rect>& last_extents,
                std::size_t classes, cv::Size size) {
  for (std::size_t g = 0; g < bits.size(); ++g) {
    cv::Mat& b = bits[g];
    if (b.size() != size || b.type() != CV_8UC1 || last_extents.size() != classes) {
      b.create(size, CV_8UC1);
      b.setTo(cv::Scalar::all(0));
      continue;
    }
    const cv::Rect all(cv::Point(0, 0), size);
    for (std::size_t k = 8 * g; k < std::min(classes, 8 * g + 8); ++k)
      if (!last_extents[k].empty()) b(last_extents[k] & all).setTo(cv::Scalar::all(0));
  }
}

}  // namespace

bool LazySource::half_classes(const observer::Detector& detector, std::vector<cv::Mat>& bits,
                              std::vector<cv::Rect>& extents) {
  if (!frame_.lazy_noise()) return false;
  if (!state_.noisy) {
    state_.noisy.emplace(detector, frame_.noise_up(), frame_.noise_down());
    // The draws that occur make the test exact: far fewer samples than the bound alone.
    std::vector<cv::Vec3s> draws;
    if (frame_.noise_draws(draws)) state_.noisy->use_draws(std::move(draws));
  }
  const observer::NoisyClasses& noisy = *state_.noisy;
  auto marks = [&noisy](const std::uint8_t* bgr) { return noisy.may_be_classified(bgr); };
  std::vector<cv::Point>& at = state_.at;
  if (!frame_.half_candidates(&noisy, marks, at, state_.values)) return false;
  const std::size_t classes = detector.classes().size();
  bits.resize(static_cast<std::size_t>(detector.class_groups()));
  clear_bits(bits, extents, classes, frame_.half_size());
  extents.assign(classes, cv::Rect());
  if (at.empty()) return true;
  detector.classify_bgr(state_.values, state_.classes);
  for (std::size_t g = 0; g < bits.size(); ++g) {
    const std::uint8_t* c = state_.classes[g].ptr<std::uint8_t>(0);
    for (std::size_t i = 0; i < at.size(); ++i) {
      if (!c[i]) continue;
      bits[g].at<std::uint8_t>(at[i]) = c[i];
      for (std::size_t k = 8 * g; k < std::min(extents.size(), 8 * g + 8); ++k)
        if (c[i] & (1u << (k % 8))) extents[k] |= cv::Rect(at[i], cv::Size(1, 1));
    }
  }
  return true;
}

}  // namespace coop::trial
