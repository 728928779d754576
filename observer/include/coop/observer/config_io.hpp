// The Observer's thresholds in a small stand-alone file (cv::FileStorage YAML/JSON), for a real
// webcam without a scenario. Keys: red, green: [h_min, h_max, s_min, s_max, v_min, v_max] on
// OpenCV's scale (H 0–180); min_blob_area_px; robots: a list of {id, hsv: [...]}.
#pragma once

#include <string>

#include "coop/observer/config.hpp"

namespace coop::observer {

/// Missing keys keep ObserverConfig's defaults. Throws std::runtime_error naming the file and
/// the key on a malformed value.
ObserverConfig load_observer_config(const std::string& path);

void save_observer_config(const ObserverConfig& config, const std::string& path);

}  // namespace coop::observer
