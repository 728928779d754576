// Internal: the overhead camera's lens (undistorted render → distorted frame) and its sensor
// noise.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/sim/render/camera_model.hpp"

namespace coop::sim::render {

/// Resamples a pinhole render into the distorted frame of `camera` with a fixed-point map
/// computed once. The pinhole view keeps the focal lengths and grows (or shrinks) so that every
/// frame pixel has a source: no black borders under barrel distortion.
class LensWarp {
 public:
  explicit LensWarp(const CameraModel& camera);
  bool identity() const { return identity_; }
  const cv::Matx33d& pinhole_K() const { return K_; }
  cv::Size pinhole_size() const { return size_; }
  /// src: pinhole_size(), any type remap accepts; dst: the camera's frame size.
  void apply(const cv::Mat& src, cv::Mat& dst) const;
  /// The same for the frame pixels in `frame_rect` only (dst already frame-sized, src whole):
  /// the same pixels as the whole remap there, since each depends only on its own map entry.
  void apply(const cv::Mat& src, cv::Mat& dst, const cv::Rect& frame_rect) const;
  /// A frame rectangle holding every frame pixel whose bilinear taps (border-replicated) touch
  /// `pinhole_rect`: outside it, a change inside `pinhole_rect` cannot show. Not for identity().
  cv::Rect affected(const cv::Rect& pinhole_rect) const;
  /// The fixed-point map (CV_16SC2 + CV_16UC1, as cv::convertMaps makes); empty for identity().
  const cv::Mat& map1() const { return map1_; }
  const cv::Mat& map2() const { return map2_; }
  /// Frame pixels between undistortion grid nodes (the map is bilinear in between).
  static constexpr int kStep = 8;

 private:
  // Two grid rows interpolated along the frame's columns, for the frame rows between them.
  struct AlongRows {
    explicit AlongRows(int w) : top_x(w), bottom_x(w), top_y(w), bottom_y(w) {}
    int j = -1;
    std::vector<double> top_x, bottom_x, top_y, bottom_y;
  };
  static void grid_row_along(const cv::Mat& g, int j, std::vector<double>& out);
  static void undistorted_row(const cv::Mat& gx, const cv::Mat& gy, int v, AlongRows& along,
                              cv::Mat& ux, cv::Mat& uy);
  void start_tile_taps();
  void add_tile_taps(int v);
  bool identity_ = true;
  cv::Matx33d K_;
  cv::Size size_;
  cv::Mat map1_, map2_;  // CV_16SC2 + CV_16UC1
  // Per kTile × kTile block of the frame, the pinhole pixels its taps read (inclusive bounds).
  static constexpr int kTile = 16;
  struct TapBounds {
    int x0, y0, x1, y1;
  };
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<TapBounds> tile_taps_;
};

/// Inverts OpenCV's distortion: distorted normalised (xd, yd) → undistorted (x, y), by Newton's
/// method (converges to 1e-12 where the lens model does not fold).
cv::Point2d undistort_normalised(cv::Point2d distorted, const cv::Mat& dist);
/// The same from a starting guess (e.g. the neighbouring pixel's solution).
cv::Point2d undistort_normalised(cv::Point2d distorted, cv::Point2d guess, const cv::Mat& dist);

/// Zero-mean Gaussian pixel noise from a pre-generated field, shifted by a seeded random offset
/// each frame (drawing fresh normals per frame costs several milliseconds).
class SensorNoise {
 public:
  SensorNoise() = default;
  SensorNoise(cv::Size frame, double sd, std::uint64_t seed);
  bool active() const { return !field_.empty() || !plus_.empty(); }
  /// src (BGR 8UC3, the size given at construction) plus noise into dst, saturating; dst may
  /// be src.
  void apply(const cv::Mat& src, cv::Mat& dst);
  /// This frame's window into the noise field (advances the draw, as apply does).
  cv::Rect next_window(cv::Size frame);
  /// What apply with `window` gives at src's pixels in `r`, into dst (r's size).
  void apply_region(const cv::Mat& src, const cv::Rect& window, const cv::Rect& r,
                    cv::Mat& dst) const;
  /// What apply with `window` gives at src's pixels (2x, 2y), into dst (half size, rounded as
  /// cv::resize rounds).
  void apply_half(const cv::Mat& src, const cv::Rect& window, cv::Mat& dst) const;
  /// What apply_half with `window` gives at half-size points `at` (pixels (2x, 2y) of src),
  /// into dst (1 × at.size()).
  void apply_half_points(const cv::Mat& src, const cv::Rect& window,
                         const std::vector<cv::Point>& at, cv::Mat& dst) const;
  /// Every distinct change the field makes to a pixel (B, G, R), in no particular order; empty
  /// when the field is not one of signed bytes or its range is too wide to list.
  std::vector<cv::Vec3s> draws() const;
  /// The largest change the field makes to a channel, upwards and downwards.
  int up() const { return up_; }
  int down() const { return down_; }

 private:
  void add_row(const std::uint8_t* s, int y, int x, int n, std::uint8_t* d) const;
  static constexpr int kMargin = 64;
  // The rounded noise as one signed byte per channel (8SC3) when it fits in −128 … 127 (half
  // the memory read per pixel); otherwise its positive and negative parts (8UC3 each).
  cv::Mat field_;
  cv::Mat plus_, minus_;
  int up_ = 0, down_ = 0;
  std::mt19937_64 rng_;
};

}  // namespace coop::sim::render
