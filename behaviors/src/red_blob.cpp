#include "coop/behaviors/red_blob.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "coop/platform/math.hpp"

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
  // Red must be the largest channel; then hue = 60°·(g − b)/(max − min) around 0. The 60° is
  // HSV's definition, not a tunable: red_hue_tolerance_rad sets how far from red counts.
  if (r <= g || r <= b) return false;
  const int min_c = g < b ? g : b;
  const double chroma = static_cast<double>(r - min_c);
  const double value = r / 255.0;
  const double saturation = chroma / r;
  if (value < config.min_value || saturation < config.min_saturation) return false;
  const double hue_rad = (kPi / 3.0 * (static_cast<int>(g) - static_cast<int>(b))) / chroma;
  return std::fabs(hue_rad) <= config.hue_tolerance_rad;
}

namespace {

struct Component {
  int pixels = 0;
  double sum_x = 0.0, sum_y = 0.0;
};

// The largest 4-connected set of marked pixels (the first found on a tie). Clears `mask`.
Component largest_component(std::vector<std::uint8_t>& mask, int w, int h) {
  Component best;
  std::vector<int> stack;
  for (int start = 0; start < w * h; ++start) {
    if (!mask[start]) continue;
    Component c;
    mask[start] = 0;
    stack.push_back(start);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int x = i % w, y = i / w;
      ++c.pixels;
      c.sum_x += x;
      c.sum_y += y;
      const int next[4] = {x > 0 ? i - 1 : -1, x + 1 < w ? i + 1 : -1, y > 0 ? i - w : -1,
                           y + 1 < h ? i + w : -1};
      for (int n : next) {
        if (n >= 0 && mask[n]) {
          mask[n] = 0;
          stack.push_back(n);
        }
      }
    }
    if (c.pixels > best.pixels) best = c;
  }
  return best;
}

}  // namespace

namespace {

// What the scan's counts mean: the same thresholds for a scanned frame and a projected one.
void finish(RedBlob& blob, int w, int h, double largest_pixels, double largest_x, double largest_y,
            const RedBlobConfig& config) {
  const double pixels = static_cast<double>(w) * static_cast<double>(h);
  blob.dark = blob.mean_value < config.dark_max_value;
  blob.fraction = static_cast<double>(blob.red_pixels) / pixels;
  blob.seen = blob.red_pixels > 0 && blob.fraction >= config.min_fraction;
  if (largest_pixels > 0) {
    // Pixel centres mapped onto −1 … +1.
    blob.column = 2.0 * ((largest_x + 0.5) / w) - 1.0;
    blob.row = 2.0 * ((largest_y + 0.5) / h) - 1.0;
  }
  if (blob.seen) {
    blob.side = blob.column < -config.centre_band
                    ? BlobSide::kLeft
                    : (blob.column > config.centre_band ? BlobSide::kRight : BlobSide::kCentre);
  }
}

}  // namespace

RedBlob detect_red_blob(const ImageRgb& frame, const RedBlobConfig& config) {
  RedBlob blob;
  if (frame.red_scan.valid && frame.width_px > 0 && frame.height_px > 0) {
    const RedScan& s = frame.red_scan;
    blob.red_pixels = static_cast<int>(std::lround(s.red_pixels));
    blob.mean_value = s.mean_value;
    finish(blob, frame.width_px, frame.height_px, s.largest_pixels, s.largest_x_px, s.largest_y_px,
           config);
    return blob;
  }
  const std::size_t pixels =
      frame.width_px > 0 && frame.height_px > 0
          ? static_cast<std::size_t>(frame.width_px) * static_cast<std::size_t>(frame.height_px)
          : 0;
  if (pixels == 0 || frame.rgb.size() < pixels * 3) {
    blob.dark = true;
    return blob;
  }
  const int w = frame.width_px, h = frame.height_px;
  std::vector<std::uint8_t> red(pixels, 0);
  // A saturation below `keep`/1024 is below min_saturation whatever the rounding: most of a
  // frame (floor, walls) is rejected in integers before is_red's divisions.
  const int keep =
      config.min_saturation > 0.0
          ? std::max(
                0, static_cast<int>(std::floor(std::min(config.min_saturation, 1.0) * 1024.0)) - 1)
          : 0;
  // Whole numbers: the sum is the one a double accumulates, exactly (far below 2^53).
  std::uint64_t sum_value = 0;
  const std::uint8_t* p = frame.rgb.data();
  for (std::size_t i = 0; i < pixels; ++i, p += 3) {
    const std::uint8_t r = p[0], g = p[1], b = p[2];
    const std::uint8_t max_c = r > g ? (r > b ? r : b) : (g > b ? g : b);
    sum_value += max_c;
    if (r <= g || r <= b || (r - (g < b ? g : b)) * 1024 < r * keep) continue;
    if (is_red(r, g, b, config)) {
      red[i] = 1;
      ++blob.red_pixels;
    }
  }
  blob.mean_value = static_cast<double>(sum_value) / (255.0 * static_cast<double>(pixels));
  const Component largest = blob.red_pixels > 0 ? largest_component(red, w, h) : Component{};
  finish(blob, w, h, largest.pixels, largest.pixels > 0 ? largest.sum_x / largest.pixels : 0.0,
         largest.pixels > 0 ? largest.sum_y / largest.pixels : 0.0, config);
  return blob;
}

}  // namespace coop
