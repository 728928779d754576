// The Khepera IV backend: the platform interfaces on libkhepera 2.1. C++14.
//
// One KheperaRobot owns the dsPIC handle and the camera; it is not copyable. Every path out —
// normal exit (destructor), SIGINT/SIGTERM (the loop checks stop_requested()), an exception
// (the destructor runs during unwinding), the watchdog (no control tick for 200 ms) and
// repeated I2C failures — ends in safe_stop(): wheels 0,0 → idle mode → LEDs off → camera
// stopped and released. The stop is latched: afterwards wheel and LED commands are ignored and
// the program should exit.
//
// libkhepera's convention: 0 is success, anything else a failure whatever its sign (kh4_* give
// +55/+56 on an I2C failure, +58 with no handle; kh4_init −1; kb_camera_init −1…−8 or −errno).
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "coop/platform/robot.hpp"

struct knet_dev_s;

namespace coop {
namespace khepera {

/// A clock in seconds (monotonic on the robot; injected by tests).
using Clock = std::function<double()>;
/// Where the backend reports failures (one line each, no newline). May be called from the
/// watchdog thread: it must be thread-safe.
using LogSink = std::function<void(const std::string&)>;

class KheperaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct KheperaConfig {
  // Speed-profile ramp, libkhepera units (K-Team defaults): + acc_inc units every
  // (acc_div + 1) 10 ms loops, so about 300 units/s² ≈ 0.20 m/s².
  int acc_inc = 3;
  int acc_div = 0;
  int min_speed_acc = 20;  ///< units: below this the profile starts at once
  int min_speed_dec = 1;
  /// kh4_SetSpeedProfile's max_speed goes to the position-control speed register: it is no cap
  /// in speed-profile mode. kh4_units_from_mps (units.hpp) is what limits the speed.
  int max_speed_units = 1200;
  unsigned camera_width_px = 192;
  unsigned camera_height_px = 144;
  bool use_camera = true;
  /// The sensor's frame period at 192 × 144 (about 16 fps). kb_frameRead reads three frames
  /// and keeps the last, so one read takes about three periods.
  double camera_frame_period_s = 1.0 / 16.0;
  /// Shutdown waits this long for the capture thread (a kb_frameRead can block forever), then
  /// leaves it and goes on: the whole stop stays within 1 s.
  double camera_join_timeout_s = 0.5;
  double watchdog_timeout_s = 0.2;  ///< no control tick for this long → safe stop
  /// This many failed dsPIC calls in a row (wheels, IR, LEDs, battery) → safe stop. At 50 Hz
  /// with two calls a tick that is 0.1 s of a dead I2C bus; single glitches are only logged.
  int max_consecutive_i2c_failures = 10;
  /// A failed kh4_set_speed(0, 0) in the safe stop is tried again this many times,
  /// stop_retry_interval_s apart (0.3 s in all): the dsPIC keeps its last speed, so a bus that
  /// comes back within that time must still hear the stop.
  int stop_retries = 10;
  double stop_retry_interval_s = 0.03;
};

/// kb_frameRead reads this many frames per call and returns the last.
constexpr int kFramesPerRead = 3;

/// A libkhepera kh4_* result by name: "55 (KB_ERROR_KH4RCVERR: I2C read from the dsPIC failed)".
std::string kh4_error_name(int code);
/// A kb_camera_init result by name (K-Team's codes −1…−8, −errno, 1–3 size adjusted).
std::string camera_init_code_name(int code);

/// Battery state from kh4_battery_status (DS2781 gauge).
struct BatteryStatus {
  double voltage_v = 0.0;
  double current_a = 0.0;  ///< negative while discharging
  double temperature_c = 0.0;
  double remaining_mah = 0.0;
  int remaining_percent = 0;
};

/// Decodes kh4_proximity_ir's 24 bytes: 12 little-endian uint16 read through unsigned char
/// (a plain char is signed on some ABIs and would smear bytes > 127). 0–7 ring, 8–11 ground.
std::array<std::uint16_t, 12> decode_ir_buffer(const char* buf24);
/// Decodes kh4_battery_status's first 12 bytes (K-Team's scale factors).
BatteryStatus decode_battery_buffer(const char* buf12);
/// 8-bit colour channel to the LEDs' 6-bit range 0–63 (rounded).
int led_level_from_8bit(std::uint8_t value);

class KheperaRobot {
 public:
  /// kh4_init, knet_open("Khepera4:dsPic", KNET_BUS_I2C, 0, NULL), speed profile, speed-profile
  /// mode, camera at the configured size (accepting libkhepera's adjustment, codes 1–3), and
  /// the capture thread. Throws KheperaError naming the call and its code (after releasing
  /// what it had opened). Failures later on go to `log` (default: stderr).
  KheperaRobot(const KheperaConfig& config, Clock clock, LogSink log = LogSink());
  ~KheperaRobot();
  KheperaRobot(const KheperaRobot&) = delete;
  KheperaRobot& operator=(const KheperaRobot&) = delete;

  Wheels& wheels() { return wheels_; }
  IrRing& ir() { return ir_; }
  Camera& camera() { return camera_; }
  TopLed& led() { return led_; }
  /// The Robot bundle the behaviours borrow for a tick.
  Robot view(int id, ObserverFeed* observer, PeerLink* peers);

  /// Call once per control tick: feeds the watchdog.
  void control_tick(double now_s);
  /// Checks the watchdog at `now_s`; trips (safe stop) if no tick for watchdog_timeout_s.
  /// Returns true once tripped. Called by the watchdog thread, or by tests with their clock.
  bool service_watchdog(double now_s);
  /// Runs service_watchdog(clock()) every `period_s` on a thread until safe stop.
  void start_watchdog_thread(double period_s = 0.02);

  /// The shutdown sequence; idempotent, thread-safe.
  void safe_stop();
  /// True once the shutdown sequence has completed.
  bool stopped() const { return stop_done_.load(); }
  bool watchdog_tripped() const { return watchdog_tripped_.load(); }
  /// True once max_consecutive_i2c_failures dsPIC calls in a row failed (and the robot stopped).
  bool i2c_tripped() const { return i2c_tripped_.load(); }
  /// Failed dsPIC calls so far (all of them, not only consecutive ones).
  long i2c_failures() const { return i2c_failures_.load(); }
  /// Failed IR reads so far (each kept the last good values).
  long ir_failures() const { return ir_failures_.load(); }

  /// False if the read failed (*out untouched).
  bool read_battery(BatteryStatus* out);
  /// The latest good ground IR values (indices 8–11 of the buffer), from ir().read().
  std::array<std::uint16_t, 4> ground_ir() const;
  /// kb_camera_init's result (0, or 1–3 if it adjusted the size) and the size in use.
  int camera_init_code() const { return camera_code_; }
  /// Seconds since the newest frame was stamped (since the capture started if none yet).
  double camera_frame_age_s(double now_s);
  /// A frame older than two reads and a period (≈ 0.44 s at 16 fps) means the camera stalled.
  double camera_stall_age_s() const;
  /// Failed kb_frameRead calls so far.
  long camera_read_failures() const;
  /// True if shutdown gave up waiting for a blocked kb_frameRead and left its thread.
  bool camera_abandoned() const { return camera_abandoned_.load(); }

 private:
  class KhWheels : public Wheels {
   public:
    explicit KhWheels(KheperaRobot* r) : r_(r) {}
    void set_speeds(double left_mps, double right_mps) override;

   private:
    KheperaRobot* r_;
  };
  class KhIr : public IrRing {
   public:
    explicit KhIr(KheperaRobot* r) : r_(r) {}
    IrReadings read() override;

   private:
    KheperaRobot* r_;
  };
  class KhCamera : public Camera {
   public:
    explicit KhCamera(KheperaRobot* r) : r_(r) {}
    const ImageRgb& latest() override;

   private:
    KheperaRobot* r_;
  };
  class KhLed : public TopLed {
   public:
    explicit KhLed(KheperaRobot* r) : r_(r) {}
    void set(Rgb8 colour) override;

   private:
    KheperaRobot* r_;
  };

  struct Capture;  // shared with the capture thread, which may outlive this object

  static void capture_loop(std::shared_ptr<Capture> c, std::size_t bytes);
  void configure_dspic();
  void open_camera();
  void stop_camera_locked();
  void stop_watchdog_thread();
  // Counts a dsPIC call's result; true if it succeeded. Caller holds dev_mutex_.
  bool dspic_ok_locked(const char* call, int rc);
  // After a dsPIC call, outside dev_mutex_: the safe stop once the failures tripped.
  void stop_if_i2c_tripped();
  void log(const std::string& line);

  KheperaConfig config_;
  Clock clock_;
  LogSink log_;
  knet_dev_s* dev_ = nullptr;
  mutable std::mutex dev_mutex_;        // dsPIC calls from the control and watchdog threads
  std::atomic<bool> stopped_{false};    // stop begun: commands are ignored from here on
  std::atomic<bool> stop_done_{false};  // shutdown sequence completed
  std::atomic<bool> watchdog_tripped_{false};
  std::atomic<bool> i2c_tripped_{false};
  std::atomic<long> i2c_failures_{0};
  std::atomic<long> ir_failures_{0};
  int consecutive_i2c_failures_ = 0;  // guarded by dev_mutex_
  double last_tick_s_ = 0.0;          // guarded by watchdog_mutex_

  KhWheels wheels_{this};
  KhIr ir_{this};
  KhCamera camera_{this};
  KhLed led_{this};
  std::array<std::uint16_t, 4> ground_{};  // guarded by dev_mutex_
  IrReadings last_ir_;                     // the last good reading, guarded by dev_mutex_

  // Camera: the capture thread fills Capture::back; latest() copies it to `front_` when newer.
  bool camera_open_ = false;
  int camera_code_ = 0;
  std::shared_ptr<Capture> capture_;
  ImageRgb front_;
  std::thread capture_thread_;
  std::atomic<bool> camera_abandoned_{false};

  std::mutex watchdog_mutex_;
  std::condition_variable watchdog_cv_;
  bool watchdog_quit_ = false;
  std::thread watchdog_thread_;
};

}  // namespace khepera
}  // namespace coop
