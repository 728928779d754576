#include "coop/behaviors/red_blob.hpp"

#include <cmath>
#include <cstddef>

namespace coop {

const char* to_string(BlobSide side) {
  switch (side) {
    case BlobSide::kNone:
      return "none";
    case BlobSide::kLeft:
      return "left";
    case BlobSide::kCentre:
      return "centre";
    case BlobSide::kRight:
      return "right";
  }
  return "?";
}

RedBlobConfig RedBlobConfig::from_params(const BehaviorParams& params) {
  RedBlobConfig c;
  c.hue_tolerance_rad = params.red_hue_tolerance_rad;
  c.min_saturation = params.red_min_saturation;
  c.min_value = params.red_min_value;
  c.min_fraction = params.red_min_fraction;
  c.centre_band = params.eye_centre_band;
  c.dark_max_value = params.dark_max_value;
  return c;
}

bool is_red(std::uint8_t r, std::uint8_t g, std::uint8_t b, const RedBlobConfig& config) {
  // Red must be the largest channel; then hue = 60°·(g − b)/(max − min) around 0.
  if (r <= g || r <= b) return false;
  const int min_c = g < b ? g : b;
  const double chroma = static_cast<double>(r - min_c);
  const double value = r / 255.0;
  const double saturation = chroma / r;
  if (value < config.min_value || saturation < config.min_saturation) return false;
  const double hue_rad =
      (1.0471975511965976 * (static_cast<int>(g) - static_cast<int>(b))) / chroma;
  return std::fabs(hue_rad) <= config.hue_tolerance_rad;
}

RedBlob detect_red_blob(const ImageRgb& frame, const RedBlobConfig& config) {
  RedBlob blob;
  const std::size_t pixels =
      frame.width_px > 0 && frame.height_px > 0
          ? static_cast<std::size_t>(frame.width_px) * static_cast<std::size_t>(frame.height_px)
          : 0;
  if (pixels == 0 || frame.rgb.size() < pixels * 3) {
    blob.dark = true;
    return blob;
  }
  double sum_x = 0.0, sum_y = 0.0, sum_value = 0.0;
  const std::uint8_t* p = frame.rgb.data();
  for (int y = 0; y < frame.height_px; ++y) {
    for (int x = 0; x < frame.width_px; ++x, p += 3) {
      const std::uint8_t r = p[0], g = p[1], b = p[2];
      const std::uint8_t max_c = r > g ? (r > b ? r : b) : (g > b ? g : b);
      sum_value += max_c;
      if (is_red(r, g, b, config)) {
        ++blob.red_pixels;
        sum_x += x;
        sum_y += y;
      }
    }
  }
  blob.mean_value = sum_value / (255.0 * static_cast<double>(pixels));
  blob.dark = blob.mean_value < config.dark_max_value;
  blob.fraction = static_cast<double>(blob.red_pixels) / static_cast<double>(pixels);
  blob.seen = blob.red_pixels > 0 && blob.fraction >= config.min_fraction;
  if (blob.red_pixels > 0) {
    // Pixel centres mapped onto −1 … +1.
    const double cx = (sum_x / blob.red_pixels + 0.5) / frame.width_px;
    const double cy = (sum_y / blob.red_pixels + 0.5) / frame.height_px;
    blob.column = 2.0 * cx - 1.0;
    blob.row = 2.0 * cy - 1.0;
  }
  if (blob.seen) {
    blob.side = blob.column < -config.centre_band
                    ? BlobSide::kLeft
                    : (blob.column > config.centre_band ? BlobSide::kRight : BlobSide::kCentre);
  }
  return blob;
}

}  // namespace coop
