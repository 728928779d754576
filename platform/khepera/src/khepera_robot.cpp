#include "coop/khepera/khepera_robot.hpp"

#include <khepera/khepera.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "coop/platform/units.hpp"

namespace coop {
namespace khepera {
namespace {

std::uint16_t le16(const char* p) {
  const unsigned char lo = static_cast<unsigned char>(p[0]);
  const unsigned char hi = static_cast<unsigned char>(p[1]);
  return static_cast<std::uint16_t>(lo | (hi << 8));
}

char as_char(int v) {
  return static_cast<char>(v);
}

}  // namespace

std::array<std::uint16_t, 12> decode_ir_buffer(const char* buf) {
  std::array<std::uint16_t, 12> v{};
  for (int i = 0; i < 12; ++i) v[i] = le16(buf + 2 * i);
  return v;
}

BatteryStatus decode_battery_buffer(const char* buf) {
  BatteryStatus b;
  b.remaining_mah = le16(buf + 1) * 1.6;
  b.remaining_percent = static_cast<unsigned char>(buf[3]);
  b.current_a = static_cast<std::int16_t>(le16(buf + 4)) * 0.07813e-3;
  b.temperature_c = static_cast<std::int16_t>(le16(buf + 8)) * 0.003906;
  b.voltage_v = le16(buf + 10) * 9.76e-3;
  return b;
}

int led_level_from_8bit(std::uint8_t value) {
  return (value * 63 + 127) / 255;
}

KheperaRobot::KheperaRobot(const KheperaConfig& config, Clock clock)
    : config_(config), clock_(std::move(clock)) {
  if (kh4_init(0, NULL) != 0) throw KheperaError("kh4_init failed: is this a Khepera IV?");
  dev_ = knet_open("Khepera4:dsPic", KNET_BUS_I2C, 0, NULL);
  if (dev_ == NULL) throw KheperaError("knet_open(\"Khepera4:dsPic\") failed");
  try {
    if (kh4_SetSpeedProfile(as_char(config_.acc_inc), as_char(config_.acc_div),
                            as_char(config_.min_speed_acc), as_char(config_.min_speed_dec),
                            config_.max_speed_units, dev_) < 0 ||
        kh4_SetMode(kh4RegSpeedProfile, dev_) < 0) {
      throw KheperaError("cannot configure the speed profile on the dsPIC");
    }
    if (config_.use_camera) open_camera();
  } catch (...) {
    safe_stop();
    knet_close(dev_);
    throw;
  }
  last_tick_s_ = clock_();
}

KheperaRobot::~KheperaRobot() {
  safe_stop();
  stop_watchdog_thread();
  knet_close(dev_);
}

void KheperaRobot::open_camera() {
  unsigned w = config_.camera_width_px, h = config_.camera_height_px;
  camera_code_ = kb_camera_init(&w, &h);
  if (camera_code_ < 0) {
    throw KheperaError("kb_camera_init failed with code " + std::to_string(camera_code_));
  }
  // 1–3: libkhepera adjusted the width, the height or both; w and h hold what it chose.
  back_.width_px = front_.width_px = static_cast<int>(w);
  back_.height_px = front_.height_px = static_cast<int>(h);
  back_.rgb.assign(std::size_t(w) * h * 3, 0);
  front_.rgb = back_.rgb;
  camera_open_ = true;
  if (kb_captureStart() < 0) throw KheperaError("kb_captureStart failed");
  capturing_ = true;
  capture_thread_ = std::thread(&KheperaRobot::capture_loop, this);
}

// kb_frameRead waits for the sensor (about 60 ms at 16 fps): it runs here, never in the tick.
void KheperaRobot::capture_loop() {
  std::vector<std::uint8_t> buf(back_.rgb.size());
  while (capturing_) {
    if (kb_frameRead(buf.data()) < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));  // no busy loop on a bad camera
      continue;
    }
    const double t = clock_();
    std::lock_guard<std::mutex> lock(frame_mutex_);
    back_.rgb.swap(buf);
    back_.stamp_s = t;
    ++back_.seq;
    buf.resize(back_.rgb.size());
  }
}

void KheperaRobot::stop_camera_locked() {
  if (!camera_open_) return;
  capturing_ = false;
  if (capture_thread_.joinable()) capture_thread_.join();
  kb_captureStop();
  kb_camera_release();
  camera_open_ = false;
}

void KheperaRobot::safe_stop() {
  std::lock_guard<std::mutex> lock(dev_mutex_);
  if (stopped_.exchange(true)) return;
  kh4_set_speed(0, 0, dev_);
  kh4_SetMode(kh4RegIdle, dev_);
  kh4_SetRGBLeds(0, 0, 0, 0, 0, 0, 0, 0, 0, dev_);
  stop_camera_locked();
  stop_done_ = true;
}

Robot KheperaRobot::view(int id, ObserverFeed* observer, PeerLink* peers) {
  Robot r;
  r.id = id;
  r.wheels = &wheels_;
  r.ir = &ir_;
  r.camera = &camera_;
  r.led = &led_;
  r.observer = observer;
  r.peers = peers;
  return r;
}

void KheperaRobot::control_tick(double now_s) {
  std::lock_guard<std::mutex> lock(watchdog_mutex_);
  last_tick_s_ = now_s;
}

bool KheperaRobot::service_watchdog(double now_s) {
  if (watchdog_tripped_) return true;
  double last;
  {
    std::lock_guard<std::mutex> lock(watchdog_mutex_);
    last = last_tick_s_;
  }
  if (now_s - last <= config_.watchdog_timeout_s) return false;
  watchdog_tripped_ = true;
  safe_stop();
  return true;
}

void KheperaRobot::start_watchdog_thread(double period_s) {
  if (watchdog_thread_.joinable()) return;
  watchdog_thread_ = std::thread([this, period_s] {
    std::unique_lock<std::mutex> lock(watchdog_mutex_);
    const auto period = std::chrono::microseconds(static_cast<long>(period_s * 1e6));
    while (!watchdog_quit_ && !stopped_) {
      watchdog_cv_.wait_for(lock, period);
      if (watchdog_quit_) break;
      lock.unlock();
      service_watchdog(clock_());
      lock.lock();
    }
  });
}

void KheperaRobot::stop_watchdog_thread() {
  {
    std::lock_guard<std::mutex> lock(watchdog_mutex_);
    watchdog_quit_ = true;
  }
  watchdog_cv_.notify_all();
  if (watchdog_thread_.joinable()) watchdog_thread_.join();
}

bool KheperaRobot::read_battery(BatteryStatus* out) {
  char buf[64];
  std::memset(buf, 0, sizeof buf);
  std::lock_guard<std::mutex> lock(dev_mutex_);
  if (kh4_battery_status(buf, dev_) < 0) return false;
  *out = decode_battery_buffer(buf);
  return true;
}

std::array<std::uint16_t, 4> KheperaRobot::ground_ir() const {
  std::lock_guard<std::mutex> lock(dev_mutex_);
  return ground_;
}

void KheperaRobot::KhWheels::set_speeds(double left_mps, double right_mps) {
  std::lock_guard<std::mutex> lock(r_->dev_mutex_);
  if (r_->stopped_) return;
  kh4_set_speed(kh4_units_from_mps(left_mps), kh4_units_from_mps(right_mps), r_->dev_);
}

IrReadings KheperaRobot::KhIr::read() {
  char buf[24];
  std::memset(buf, 0, sizeof buf);
  IrReadings out;
  out.stamp_s = r_->clock_();
  std::lock_guard<std::mutex> lock(r_->dev_mutex_);
  if (r_->stopped_ || kh4_proximity_ir(buf, r_->dev_) < 0) {
    // A failed read reports "nothing near" rather than stale values; the floor never reads 0.
    return out;
  }
  const std::array<std::uint16_t, 12> v = decode_ir_buffer(buf);
  for (int i = 0; i < IrReadings::kCount; ++i) out.value[i] = v[i];
  for (int i = 0; i < 4; ++i) r_->ground_[i] = v[8 + i];
  return out;
}

const ImageRgb& KheperaRobot::KhCamera::latest() {
  std::lock_guard<std::mutex> lock(r_->frame_mutex_);
  if (r_->back_.seq != r_->front_.seq) {
    r_->front_.rgb = r_->back_.rgb;
    r_->front_.stamp_s = r_->back_.stamp_s;
    r_->front_.seq = r_->back_.seq;
  }
  return r_->front_;
}

void KheperaRobot::KhLed::set(Rgb8 c) {
  std::lock_guard<std::mutex> lock(r_->dev_mutex_);
  if (r_->stopped_) return;
  const char red = as_char(led_level_from_8bit(c.r)), green = as_char(led_level_from_8bit(c.g)),
             blue = as_char(led_level_from_8bit(c.b));
  // All three top LEDs show the marker colour: the Observer sees whichever is not occluded.
  kh4_SetRGBLeds(red, green, blue, red, green, blue, red, green, blue, r_->dev_);
}

}  // namespace khepera
}  // namespace coop
