// The renderer's lazy Observer frame as the detector's pixel source: the sensor noise is added
// only to the pixels the detector reads, and the half-resolution samples are converted to
// colour classes only where some draw of the noise could put one in a class.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/observer/detector.hpp"
#include "coop/sim/render/scene_renderer.hpp"

namespace coop::trial {

/// What a LazySource keeps between frames: the detector's noise bound (made on first use) and
/// the scratch of the marked samples (a frame's worth is too large to allocate every frame).
struct LazyState {
  std::optional<observer::NoisyClasses> noisy;
  std::vector<cv::Point> at;
  cv::Mat values;
  std::vector<cv::Mat> classes;
};

class LazySource final : public observer::FrameSource {
 public:
  /// `state`: one per detector and renderer. Both must outlive this.
  LazySource(const sim::render::LazyOverheadFrame& frame, LazyState& state)
      : frame_(frame), state_(state) {}
  cv::Size size() const override { return frame_.size(); }
  void half(cv::Mat& out) override { frame_.half(out); }
  void region(const cv::Rect& r, cv::Mat& out) override { frame_.region(r, out); }
  bool half_classes(const observer::Detector& detector, std::vector<cv::Mat>& bits,
                    std::vector<cv::Rect>& extents) override;

 private:
  const sim::render::LazyOverheadFrame& frame_;
  LazyState& state_;
};

}  // namespace coop::trial
