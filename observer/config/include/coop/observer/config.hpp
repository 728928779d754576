// The Observer's thresholds: what the colour-blob pipeline looks for. Plain data (no OpenCV), so
// a scenario can hold one without linking the Observer; read from a scenario's observer: section
// or from a small stand-alone file (config_io.hpp).
#pragma once

#include <utility>
#include <vector>

namespace coop::observer {

/// Hue–saturation–value thresholds on OpenCV's scale (H 0–180, S and V 0–255). A range whose
/// h_min > h_max wraps around 0 (red).
struct HsvRange {
  int h_min = 0, h_max = 180, s_min = 0, s_max = 255, v_min = 0, v_max = 255;
};

struct ObserverConfig {
  HsvRange red{170, 10, 120, 255, 70, 255};
  HsvRange green{45, 85, 120, 255, 70, 255};
  /// One colour range per robot id (top marker); empty = robots not tracked.
  std::vector<std::pair<int, HsvRange>> robot_colours;
  double min_blob_area_px = 30.0;
};

}  // namespace coop::observer
