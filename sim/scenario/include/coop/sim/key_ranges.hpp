// The one table of ranges for every numeric scenario key: what a real lab could have. The loader
// reads every number through it, and docs/scenarios.md's range table is this table printed
// (a test compares them). A new numeric key needs one row here; the loader refuses to read a
// number that has none.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace coop::sim {

struct KeyRange {
  /// Key path; "*" stands for any one segment (a list index, a robot id, a colour name).
  std::string key;
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;
  bool whole = false;  ///< a whole number
  std::string unit;    ///< as in the key's name ("m", "Hz", ...); "" if none
  std::string why;     ///< the physical reason for the bounds
};

/// Every row, in the order of docs/scenarios.md.
const std::vector<KeyRange>& scenario_key_ranges();

/// The row for a key path ("robots.1.pose.x_m" finds "robots.*.pose.x_m"), or nullptr.
const KeyRange* find_key_range(const std::string& key_path);

/// "[0.01, 100] kg", "(0, 90) deg".
std::string describe_range(const KeyRange& range);

/// The Markdown table of docs/scenarios.md's "Ranges" section: these rows, then the behaviour
/// parameters of behaviors/src/params.cpp.
std::string key_ranges_markdown();

/// Frame buffers of the largest overhead image the loader accepts: the renderer's RGBA readback,
/// the BGR frame, its HSV copy and masks and the lens-remap maps take about 24 bytes a pixel.
constexpr long kMaxOverheadPixels = 3840L * 2160L;  // 4K UHD: ≈ 200 MB of buffers
constexpr long kMaxEyePixels = 1280L * 960L;        // per robot, rendered every eye frame
/// A lab's fleet: the thesis had two; each robot polls every peer's flag.
constexpr std::size_t kMaxRobots = 20;

}  // namespace coop::sim
