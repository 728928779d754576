// The Observer's colour-blob pipeline: one BGR frame → raw pixel points. No prediction: whatever
// is not seen in this frame is invalid. The one memory kept is which marker is A and which is B
// (by nearness to the last frame's), so the labels do not swap as the box turns.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/observer/config.hpp"
#include "coop/observer/marker_size.hpp"
#include "coop/platform/types.hpp"

namespace coop::observer {

/// One detected colour blob, image pixels (x right, y down).
struct Blob {
  bool valid = false;       ///< seen in this frame
  cv::Point2d centroid_px;  ///< sub-pixel centroid from the contour's moments
  double area_px = 0.0;     ///< contour area (pixels²), summed over merged fragments
  cv::Rect bbox;            ///< bounding box of the blob (and its merged fragments)
};

/// Everything one frame gave: the published points plus what a metrics or debug pass wants.
struct Detections {
  std::uint32_t seq = 0;  ///< frame sequence number
  double stamp_s = 0.0;   ///< capture time, seconds
  Blob marker_a;          ///< one red marker: the one nearer the last frame's A; with no
                          ///< history, the smaller x (ties: smaller y)
  Blob marker_b;          ///< the other red marker; a marker not seen (occluded) is invalid
  Blob goal;              ///< the largest green blob
  std::vector<std::pair<int, Blob>> robots;  ///< per configured robot id, in config order
  int red_candidates = 0;  ///< red blobs above the minimum area (after merging, before splitting)
  bool split = false;      ///< the markers came from one blob split in two

  /// The raw points the board publishes.
  ObserverPoints points() const;
};

/// Keeps markers A and B on their ends frame to frame: the two largest red blobs, A the one
/// nearer the last frame's A; with no history, the smaller x (ties: smaller y). A lone blob is
/// the nearer of the two once both were seen, else A.
class MarkerLabels {
 public:
  /// `red`: the red blobs, largest first.
  void label(const std::vector<Blob>& red, Blob& marker_a, Blob& marker_b);

 private:
  std::array<bool, 2> seen_{};          ///< marker A, B seen in some earlier frame
  std::array<cv::Point2d, 2> last_px_;  ///< where A and B were last seen
};

/// Distance between two boxes' nearest edges (0 if they overlap), pixels.
double box_gap(const cv::Rect& a, const cv::Rect& b);

/// Tuning that is not in the scenario's `observer:` section.
struct DetectorOptions {
  /// Red fragments closer than this fraction of the larger one's size (sqrt of its area) are
  /// one marker: a robot standing across a marker splits it, and the two halves must not
  /// become "the two markers". The box's markers are ~6 marker sizes apart.
  double merge_gap_frac = 0.5;
  /// Find candidate blobs on every second pixel of every second row, then measure each one at
  /// full resolution in its own window. Same result for blobs of more than a few pixels at a
  /// quarter of the cost; a blob no sample hits (under ~2 px across) is missed.
  bool coarse_to_fine = true;
  /// With a marker size map: a red blob of at least this many times one marker's expected area
  /// at its place is two markers that touch or overlap in the image, and is split in two.
  double split_area_factor = 1.35;
};

class Detector;

/// Where the detector reads a frame's pixels. The detector reads every second pixel of every
/// second row, then full-resolution windows around what it found: a source may make only those
/// pixels (the simulator adds its sensor noise only there) instead of a whole frame.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual cv::Size size() const = 0;
  /// Pixel (2x, 2y) of the frame at (x, y): BGR 8UC3 of cv::resize(frame, 0.5, INTER_NEAREST)'s
  /// size.
  virtual void half(cv::Mat& out) = 0;
  /// Optional: half()'s class bits as `detector` classifies them (Detector::classify_bgr), one
  /// 8UC1 image of half()'s size per class group, and per class a rectangle outside which its
  /// bit is zero. A source that knows most pixels cannot be in any class (the simulator, from
  /// its noise-free frame) converts only the others. False: the detector converts half().
  virtual bool half_classes(const Detector& detector, std::vector<cv::Mat>& bits,
                            std::vector<cv::Rect>& extents) {
    (void)detector, (void)bits, (void)extents;
    return false;
  }
  /// The frame's pixels in `r` (inside the frame), BGR 8UC3; `out` may share the frame's memory.
  virtual void region(const cv::Rect& r, cv::Mat& out) = 0;
};

/// A whole BGR frame as a FrameSource.
class MatFrameSource final : public FrameSource {
 public:
  explicit MatFrameSource(const cv::Mat& bgr) : bgr_(bgr) {}
  cv::Size size() const override { return bgr_.size(); }
  void half(cv::Mat& out) override;
  void region(const cv::Rect& r, cv::Mat& out) override { out = bgr_(r); }

 private:
  const cv::Mat& bgr_;
};

/// Finds markers, goal and robots in BGR frames. Keeps scratch buffers: one per thread.
class Detector {
 public:
  /// Throws std::invalid_argument if a threshold is outside OpenCV's HSV scale.
  explicit Detector(ObserverConfig config, DetectorOptions options = {});

  /// Detects in an 8-bit 3-channel BGR frame (throws std::invalid_argument otherwise).
  Detections detect(const cv::Mat& bgr, std::uint32_t seq = 0, double stamp_s = 0.0);
  /// The same detections from the pixels `source` makes (the same as from its whole frame).
  Detections detect(FrameSource& source, std::uint32_t seq = 0, double stamp_s = 0.0);

  const ObserverConfig& config() const { return config_; }

  /// How large one marker looks across the image; an empty map (the default) never splits.
  void set_marker_sizes(MarkerSizeMap sizes) { sizes_ = std::move(sizes); }

  /// Colour classes are tested 8 at a time: class k is bit k % 8 of group k / 8.
  int class_groups() const { return static_cast<int>(groups_.size()); }
  /// The class bits of BGR 8UC3 pixels (any shape), one 8UC1 image per group: what detect
  /// computes for them.
  void classify_bgr(const cv::Mat& bgr, std::vector<cv::Mat>& bits) const;
  /// The colour classes: red, green, then the robots' colours in config order.
  const std::vector<HsvRange>& classes() const { return classes_; }

 private:
  /// Up to 8 colour classes tested in one pass: bit k of h[H] & s[S] & v[V] = class k.
  struct ClassGroup {
    std::array<std::uint8_t, 256> h{}, s{}, v{};
  };
  struct Fragment {
    double m00, m10, m01;
    cv::Rect bbox;
  };

  void classify(const cv::Mat& hsv, int group, cv::Mat& bits) const;
  void add_fragments(const cv::Mat& mask, cv::Point offset, std::vector<Fragment>& out);
  std::vector<Fragment> fragments_of(FrameSource& source, int cls);
  std::vector<Blob> merge(std::vector<Fragment> frags) const;
  void split_merged(FrameSource& source, std::vector<Blob>& red, bool& split);

  ObserverConfig config_;
  DetectorOptions options_;
  std::vector<ClassGroup> groups_;  ///< class k lives in group k / 8, bit k % 8
  std::vector<HsvRange> classes_;   ///< red, green, then the robots' colours
  bool coarse_ = false;             ///< this frame was classified at half resolution
  std::vector<cv::Rect> extents_;   ///< per class: its bits are zero outside
  cv::Mat small_, hsv_, mask_, roi_bgr_, roi_hsv_, roi_bits_;
  std::vector<cv::Mat> bits_;  ///< per group, for the current frame
  std::vector<std::vector<cv::Point>> contours_;
  MarkerSizeMap sizes_;
  MarkerLabels labels_;
};

/// Which noise-free colours a noise of at most `up` above and `down` below each channel may
/// carry into one of a detector's colour classes. A sound bound: value, saturation and hue
/// intervals over the box of noisy colours, one level of slack for OpenCV's rounding; false
/// means no draw of the noise can put the colour in any class. Given the draws that occur
/// (use_draws), it is exact: false if and only if none of them puts the colour in a class.
/// Keeps `detector` (which must outlive it) and a cache of exact answers: not thread-safe.
class NoisyClasses {
 public:
  NoisyClasses(const Detector& detector, int up, int down);
  /// The noise's draws, per channel in BGR order (each within −down … up): a colour the bound
  /// lets through is then converted with every draw added (saturating), once per colour.
  void use_draws(std::vector<cv::Vec3s> draws);
  /// `bgr`: one pixel's three bytes.
  bool may_be_classified(const std::uint8_t* bgr) const;

 private:
  struct Class {
    HsvRange range;
    std::array<int, 182> hues_below{};  ///< hues_below[h]: how many of 0 .. h - 1 are in range
  };
  bool any_hue(const Class& c, int h_lo, int h_hi) const;
  bool bound(const std::uint8_t* bgr) const;
  bool reached(const std::uint8_t* bgr) const;
  const Detector* detector_;
  std::vector<Class> classes_;
  int up_, down_;
  std::vector<cv::Vec3s> draws_;  ///< smallest first: a colour in a class stops at the first
  mutable std::unordered_map<int, bool> exact_;  ///< colour (B | G << 8 | R << 16) → reached
  /// The last answers, direct-mapped by colour: colour | answer << 24, or −1 when empty.
  mutable std::vector<std::int32_t> recent_;
  mutable cv::Mat noisy_;
  mutable std::vector<cv::Mat> bits_;
};

/// Splits one red blob that holds two markers along its principal axis. `expected_area_px2` is
/// one marker's area there; each half's centre is where a marker of that size would have to
/// stand for the blob to look as it does. `mask` is 0/non-zero over `blob.bbox`.
std::array<Blob, 2> split_blob(const cv::Mat& mask, const Blob& blob, double expected_area_px2);

/// Pixel mask of an HSV range (hue wraps around 0 when h_min > h_max): cv::inRange semantics.
void hsv_mask(const cv::Mat& hsv, const HsvRange& range, cv::Mat& mask, cv::Mat& scratch);

/// Draws the detections on a copy of the frame: markers A/B, goal, robots, the goal–marker
/// lines D1 and D2 and the text D1, D2, delta = |D1 - D2| in pixels.
cv::Mat draw_overlay(const cv::Mat& bgr, const Detections& detections);

}  // namespace coop::observer
