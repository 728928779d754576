// Plain data exchanged between behaviours and a platform. C++14.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace coop {

/// An RGB colour with 8 bits per channel.
struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// The Khepera IV's 8-sensor IR ring, raw values 0–1023 (higher = nearer; never 0 in practice,
/// the floor reflects). Index 0 back-left (+135°), 1 left (+90°), 2 front-left (+45°),
/// 3 front (0°), 4 front-right (−45°), 5 right (−90°), 6 back-right (−135°), 7 back (180°).
struct IrReadings {
  enum Index { kBackLeft = 0, kLeft, kFrontLeft, kFront, kFrontRight, kRight, kBackRight, kBack };
  static constexpr int kCount = 8;
  std::array<std::uint16_t, kCount> value{};
  /// Time of the reading on the robot's clock, seconds.
  double stamp_s = 0.0;
};

/// One camera frame, RGB24, rows top first.
/// A red-blob scan made without pixels (the simulator's projected eye, docs/cameras.md): what
/// detect_red_blob would count in the frame. Real cameras leave it invalid.
struct RedScan {
  bool valid = false;
  double red_pixels = 0.0;      ///< pixels that pass the red test
  double largest_pixels = 0.0;  ///< the largest red blob's pixels
  double largest_x_px = 0.0;    ///< its centroid, pixel centres (0 = the first column's)
  double largest_y_px = 0.0;
  double mean_value = 0.0;  ///< mean HSV value of the frame, 0–1
};

struct ImageRgb {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgb;  ///< width_px * height_px * 3 bytes
  /// Capture time on the robot's clock, seconds.
  double stamp_s = 0.0;
  /// Increments with every new frame; 0 = no frame yet.
  std::uint32_t seq = 0;
  /// When valid, `rgb` may be empty and the scan stands for it.
  RedScan red_scan;
};

/// A point in the Observer's image, in pixels (x right, y down, origin at the top-left corner).
struct PixelPoint {
  double x_px = 0.0;
  double y_px = 0.0;
  /// Detected in this frame. An undetected point is invalid, never a stale copy.
  bool valid = false;
};

/// A robot's top marker as seen by the Observer.
struct RobotPoint {
  int robot_id = 0;
  PixelPoint point;
};

/// What the Observer publishes each frame: raw pixels only, no tracking, no world coordinates.
struct ObserverPoints {
  PixelPoint marker_a;  ///< one red box marker (the two are not told apart)
  PixelPoint marker_b;  ///< the other red box marker
  PixelPoint goal;      ///< the green goal
  std::vector<RobotPoint> robots;
  /// Observer frame sequence number; 0 = nothing received yet.
  std::uint32_t seq = 0;
  /// Capture time of the frame, on the reader's clock, seconds (a network link translates it).
  double stamp_s = 0.0;
};

/// A robot's coordination flag, shared with its peers.
enum class Status : std::uint8_t { kInactive = 0, kWaiting = 1, kActive = 2 };

/// The latest status flag heard from one peer.
struct PeerStatus {
  int robot_id = 0;
  Status status = Status::kInactive;
  /// When it was last heard, on the reader's clock, seconds.
  double stamp_s = 0.0;
  /// Its push vote (behavior.push_vote_k): how many WAITING robots it counted, itself
  /// included, when it last published; 0 when it is not WAITING.
  int votes = 0;
};

}  // namespace coop
