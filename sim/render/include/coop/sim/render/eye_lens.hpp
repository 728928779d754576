// The Khepera IV eye's lens. Its wide-angle lens sees about 131° across the 192 px image
// (K-Team's figure) with the sensor's ~89 px focal length at the centre: an equisolid-angle
// mapping, r = 2f·sin(θ/2). OpenGL draws pinholes only, so the scene is drawn through a wide
// pinhole (the source) at the centre's resolution and remapped to the lens's image.
#pragma once

#include <opencv2/core.hpp>

#include "coop/sim/scenario.hpp"

namespace coop::sim::render {

/// The pinhole the eye's scene is drawn through: the eye's own for a pinhole lens.
struct EyeSource {
  cv::Size size;
  double focal_px = 0.0;
};
EyeSource eye_source(const EyeCameraConfig& eye);

class EyeLensMap {
 public:
  explicit EyeLensMap(const EyeCameraConfig& eye);

  bool pinhole() const { return eye_.lens == EyeLens::kPinhole; }
  /// The lens's focal length at the image centre, pixels.
  double focal_px() const { return f_; }
  cv::Size source_size() const { return source_.size; }

  /// The eye image (RGBA8, the eye's size) from a source frame (RGBA8, source_size()). Rays
  /// beyond the source's reach (the image corners) take the nearest source pixel.
  void apply(const cv::Mat& source_rgba, cv::Mat& eye_rgba) const;
  /// The same from a source framed by a one-pixel copy of its edge pixels (RGBA8,
  /// source_size() + 2 each way; replicate_edge makes the frame): every tap then lies inside,
  /// the remap's fast path. Not for a pinhole lens.
  void apply_framed(const cv::Mat& framed_rgba, cv::Mat& eye_rgba) const;
  /// Copies the edge pixels of `framed`'s interior onto its one-pixel frame.
  static void replicate_edge(cv::Mat& framed);

  /// Where eye-image point (u, v) samples the source, source pixels (unclamped: beyond the
  /// source for the corners). The identity for a pinhole lens.
  cv::Point2d source_point(double u, double v) const;
  /// Where a ray (camera frame: x right, y down, z forward) lands in the eye image, pixels.
  cv::Point2d project(const cv::Vec3d& ray) const;

 private:
  EyeCameraConfig eye_;
  double f_ = 0.0;
  EyeSource source_;
  cv::Mat map1_, map2_;  ///< fixed-point remap tables (cv::convertMaps)
  /// map1_ for the framed source: the integer parts clamped to −1 … size − 1 (where both taps
  /// read the edge pixel, as the border replication made them) and shifted by the frame.
  cv::Mat framed_map1_;
};

}  // namespace coop::sim::render
