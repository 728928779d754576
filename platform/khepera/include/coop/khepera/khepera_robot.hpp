// The Khepera IV backend: the platform interfaces on libkhepera 2.1. C++14.
//
// One KheperaRobot owns the dsPIC handle and the camera; it is not copyable. Every path out —
// normal exit (destructor), SIGINT/SIGTERM (the loop checks stop_requested()), an exception
// (the destructor runs during unwinding), and the watchdog (no control tick for 200 ms) — ends
// in safe_stop(): wheels 0,0 → idle mode → LEDs off → camera stopped and released. The stop is
// latched: afterwards wheel and LED commands are ignored and the program should exit.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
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
  int max_speed_units = 1200;  ///< profile's top speed (1200 units ≈ 0.81 m/s)
  unsigned camera_width_px = 192;
  unsigned camera_height_px = 144;
  bool use_camera = true;
  double watchdog_timeout_s = 0.2;  ///< no control tick for this long → safe stop
};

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
  /// the capture thread. Throws KheperaError (after releasing what it had opened).
  KheperaRobot(const KheperaConfig& config, Clock clock);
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

  /// False if the read failed.
  bool read_battery(BatteryStatus* out);
  /// The latest ground IR values (indices 8–11 of the buffer), from the last ir().read().
  std::array<std::uint16_t, 4> ground_ir() const;
  /// kb_camera_init's result (0, or 1–3 if it adjusted the size) and the size in use.
  int camera_init_code() const { return camera_code_; }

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

  void open_camera();
  void capture_loop();
  void stop_camera_locked();
  void stop_watchdog_thread();

  KheperaConfig config_;
  Clock clock_;
  knet_dev_s* dev_ = nullptr;
  mutable std::mutex dev_mutex_;        // dsPIC calls from the control and watchdog threads
  std::atomic<bool> stopped_{false};    // stop begun: commands are ignored from here on
  std::atomic<bool> stop_done_{false};  // shutdown sequence completed
  std::atomic<bool> watchdog_tripped_{false};
  double last_tick_s_ = 0.0;  // guarded by watchdog_mutex_

  KhWheels wheels_{this};
  KhIr ir_{this};
  KhCamera camera_{this};
  KhLed led_{this};
  std::array<std::uint16_t, 4> ground_{};

  // Camera: a capture thread fills `back_`; latest() copies it to `front_` when newer.
  bool camera_open_ = false;
  int camera_code_ = 0;
  std::mutex frame_mutex_;
  ImageRgb back_, front_;
  std::atomic<bool> capturing_{false};
  std::thread capture_thread_;

  std::mutex watchdog_mutex_;
  std::condition_variable watchdog_cv_;
  bool watchdog_quit_ = false;
  std::thread watchdog_thread_;
};

}  // namespace khepera
}  // namespace coop
