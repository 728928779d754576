// The simulator's side of the simulator-libkhepera (platform/khepera_sim): a Unix-socket server
// that answers the robot processes' libkhepera calls from the world it owns.
//
// Wheel commands and LEDs go into the world; IR readings, eye frames and the battery come back.
// Requests are served on the server's own thread, so a slow Observer frame on the simulator's
// main thread never delays a robot's I2C call past its 200 ms watchdog. Every access to the
// world, by that thread or by the owner, holds world_mutex(). A kb_frameRead is answered by
// release_due_frames() (the owner calls it after each step, on the thread that owns the OpenGL
// context) once the simulated sensor has delivered its third frame since the request
// (libkhepera reads three frames and keeps the last), on the world's clock.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "coop/platform/types.hpp"
#include "coop/sim/world.hpp"

namespace coop::robot_link {

/// Renders robot `index`'s eye from the world as it is now.
using EyeFn = std::function<void(int robot_index, ImageRgb& out)>;

/// Faults injected at the library level, in simulated seconds [start_s, start_s + duration_s).
struct LibraryFaults {
  double i2c_fail_start_s = -1.0;  ///< dsPIC calls return +55 / +56 (negative: never)
  double i2c_fail_duration_s = 0.0;
  double frame_stall_start_s = -1.0;  ///< the first kb_frameRead from then on stalls
  double frame_stall_duration_s = 0.0;
};

/// What the server saw of one robot.
struct RobotLinkCounters {
  std::uint64_t requests = 0;
  std::uint64_t frames = 0;      ///< kb_frameRead answered with a frame
  std::uint64_t i2c_errors = 0;  ///< dsPIC calls answered with an injected error
  std::uint64_t bad_requests = 0;
};

class RobotLinkServer {
 public:
  /// Listens on `socket_path` (an existing file there is replaced). Throws std::runtime_error.
  RobotLinkServer(const std::string& socket_path, sim::World& world, EyeFn eye,
                  LibraryFaults faults = {});
  ~RobotLinkServer();
  RobotLinkServer(const RobotLinkServer&) = delete;
  RobotLinkServer& operator=(const RobotLinkServer&) = delete;

  /// Held by the server thread while it touches the world; hold it to step or read the world.
  std::mutex& world_mutex();
  /// Answers the frame reads that are due at the world's current time (renders their eyes).
  /// Takes world_mutex() itself.
  void release_due_frames();
  /// From now on frame reads fail at once, as a stopped stream's would (shutdown: the robots
  /// join their camera thread).
  void set_draining();

  /// True once robot `index` has opened its dsPIC and (if `camera`) its camera channel.
  bool connected(int index, bool camera) const;
  RobotLinkCounters counters(int index) const;
  const std::string& socket_path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

/// kh4_proximity_ir's 24 bytes for a ring reading and four ground values (little-endian).
std::vector<std::uint8_t> encode_ir_buffer(const IrReadings& ring, std::uint16_t ground);
/// kh4_battery_status's first 12 bytes for a plausible, steady battery (7.4 V, 80 %).
std::vector<std::uint8_t> simulated_battery_buffer();
/// When a frame read at `now_s` returns: kb_frameRead takes three sensor frames, so a loop that
/// reads back to back gets a new image at `eye_rate_hz` (eye.rate_hz, as in process); the sensor
/// runs at 3 × eye_rate_hz from t = 0, and the read returns at its third frame boundary.
double frame_read_due_s(double now_s, double eye_rate_hz);

}  // namespace coop::robot_link
