// The robot eye's small vision helper: where the red is, how much of it, and whether the eye is
// blind (pressed against the box). Plain C++14 on ImageRgb, no OpenCV.
#pragma once

#include "coop/behaviors/params.hpp"
#include "coop/platform/types.hpp"

namespace coop {

enum class BlobSide { kNone, kLeft, kCentre, kRight };

const char* to_string(BlobSide side);

/// Thresholds of the red test; from_params() takes them from BehaviorParams.
struct RedBlobConfig {
  double hue_tolerance_rad = 0.349;  ///< |hue| ≤ this (HSV hue, 0 = red)
  double min_saturation = 0.47;      ///< HSV saturation, 0–1
  double min_value = 0.27;           ///< HSV value, 0–1
  double min_fraction = 0.002;       ///< fraction of red pixels that counts as "red seen"
  double centre_band = 0.15;         ///< |column| ≤ this is the centre (−1 left edge, +1 right)
  double dark_max_value = 0.08;      ///< mean value below this: the eye is blind

  static RedBlobConfig from_params(const BehaviorParams& params);
};

struct RedBlob {
  int red_pixels = 0;
  double fraction = 0.0;  ///< red pixels / all pixels
  /// Centroid of the largest connected red blob (the nearest marker: steering to the centroid
  /// of all red pixels would lead between the box's two markers, to its middle).
  double column = 0.0;      ///< −1 (left edge) … +1 (right edge); 0 if none
  double row = 0.0;         ///< −1 (top) … +1 (bottom); 0 if none
  double mean_value = 0.0;  ///< mean HSV value of the frame, 0–1
  bool seen = false;        ///< fraction ≥ min_fraction
  bool dark = false;        ///< mean_value < dark_max_value (or no frame)
  BlobSide side = BlobSide::kNone;
};

/// True if the pixel passes the HSV-like red test.
bool is_red(std::uint8_t r, std::uint8_t g, std::uint8_t b, const RedBlobConfig& config);

/// Scans the frame once. An empty or malformed frame gives an unseen, dark blob.
RedBlob detect_red_blob(const ImageRgb& frame, const RedBlobConfig& config);

}  // namespace coop
