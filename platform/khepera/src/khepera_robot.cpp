#include "coop/khepera/khepera_robot.hpp"

#include <khepera/khepera.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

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

std::string kh4_error_name(int code) {
  const char* what = nullptr;
  switch (code) {
    case 55:
      what = "KB_ERROR_KH4RCVERR: I2C read from the dsPIC failed";
      break;
    case 56:
      what = "KB_ERROR_KH4SENERR: I2C write to the dsPIC failed";
      break;
    case 58:
      what = "KB_ERROR_KH4KBNOTINIT: no dsPIC handle";
      break;
    case -1:
      what = "failed";
      break;
    default:
      what = code < 0 ? std::strerror(-code) : "unknown libkhepera error";
      break;
  }
  return std::to_string(code) + " (" + what + ")";
}

std::string camera_init_code_name(int code) {
  static const char* const kTeam[] = {"ok",
                                      "not a V4L2 device (VIDIOC_QUERYCAP: EINVAL)",
                                      "not a video capture device",
                                      "no streaming I/O (capabilities)",
                                      "cannot open /dev/video6",
                                      "cannot run media-pipes.sh",
                                      "media-pipes.sh failed",
                                      "cannot run media-formats.sh",
                                      "media-formats.sh failed"};
  static const char* const adjusted[] = {"", "width adjusted", "height adjusted",
                                         "width and height adjusted"};
  const char* what;
  if (code >= 0 && code <= 3) {
    what = code == 0 ? kTeam[0] : adjusted[code];
  } else if (code < 0 && code >= -8) {
    what = kTeam[-code];
  } else if (code < 0) {
    what = std::strerror(-code);  // a V4L2 ioctl's -errno
  } else {
    what = "unknown kb_camera_init result";
  }
  return std::to_string(code) + " (" + what + ")";
}

// The capture thread's state. Shared so that a thread left blocked in kb_frameRead at shutdown
// touches only this, never the destroyed robot.
struct KheperaRobot::Capture {
  Clock clock;
  std::mutex mutex;
  std::condition_variable finished_cv;
  bool quit = false;       // guarded by mutex
  bool finished = false;   // guarded by mutex
  ImageRgb back;           // guarded by mutex
  long read_failures = 0;  // guarded by mutex
};

// kb_frameRead waits for three frames (about 190 ms at 16 fps) and can block forever on a
// stalled sensor: it runs here, never in the tick.
void KheperaRobot::capture_loop(std::shared_ptr<Capture> c, std::size_t bytes) {
  std::vector<std::uint8_t> buf(bytes);
  std::unique_lock<std::mutex> lock(c->mutex);
  while (!c->quit) {
    lock.unlock();
    const int rc = kb_frameRead(buf.data());
    lock.lock();
    if (c->quit) break;  // left behind at shutdown: touch nothing of the robot's any more
    if (rc != 0) {
      ++c->read_failures;
      lock.unlock();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));  // no busy loop on a bad camera
      lock.lock();
      continue;
    }
    lock.unlock();
    const double t = c->clock();  // the last of the three frames was exposed just now
    lock.lock();
    c->back.rgb.swap(buf);
    c->back.stamp_s = t;
    ++c->back.seq;
    buf.resize(bytes);
  }
  c->finished = true;
  c->finished_cv.notify_all();
}

KheperaRobot::KheperaRobot(const KheperaConfig& config, Clock clock, LogSink log)
    : config_(config), clock_(std::move(clock)), log_(std::move(log)) {
  const int rc = kh4_init(0, NULL);
  if (rc != 0) {
    throw KheperaError("kh4_init failed with " + kh4_error_name(rc) + ": is this a Khepera IV?");
  }
  dev_ = knet_open("Khepera4:dsPic", KNET_BUS_I2C, 0, NULL);
  if (dev_ == NULL) throw KheperaError("knet_open(\"Khepera4:dsPic\") failed");
  try {
    configure_dspic();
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

void KheperaRobot::configure_dspic() {
  int rc = kh4_SetSpeedProfile(as_char(config_.acc_inc), as_char(config_.acc_div),
                               as_char(config_.min_speed_acc), as_char(config_.min_speed_dec),
                               config_.max_speed_units, dev_);
  if (rc != 0) throw KheperaError("kh4_SetSpeedProfile failed with " + kh4_error_name(rc));
  rc = kh4_SetMode(kh4RegSpeedProfile, dev_);
  if (rc != 0) {
    throw KheperaError("kh4_SetMode(kh4RegSpeedProfile) failed with " + kh4_error_name(rc));
  }
}

void KheperaRobot::open_camera() {
  unsigned w = config_.camera_width_px, h = config_.camera_height_px;
  camera_code_ = kb_camera_init(&w, &h);
  if (camera_code_ < 0 || camera_code_ > 3) {
    // K-Team's release is safe after a failed init (it closes whatever it opened).
    kb_camera_release();
    throw KheperaError("kb_camera_init failed with " + camera_init_code_name(camera_code_));
  }
  // 1–3: libkhepera adjusted the width, the height or both; w and h hold what it chose.
  capture_ = std::make_shared<Capture>();
  capture_->clock = clock_;
  capture_->back.width_px = front_.width_px = static_cast<int>(w);
  capture_->back.height_px = front_.height_px = static_cast<int>(h);
  const std::size_t bytes = std::size_t(w) * h * 3;
  capture_->back.rgb.assign(bytes, 0);
  front_.rgb = capture_->back.rgb;
  // Until the first frame arrives its age counts from now.
  capture_->back.stamp_s = front_.stamp_s = clock_();
  camera_open_ = true;
  const int rc = kb_captureStart();
  if (rc != 0) throw KheperaError("kb_captureStart failed with code " + std::to_string(rc));
  capture_thread_ = std::thread(capture_loop, capture_, bytes);
}

void KheperaRobot::stop_camera_locked() {
  if (!camera_open_) return;
  camera_open_ = false;
  bool finished = true;
  if (capture_thread_.joinable()) {
    std::unique_lock<std::mutex> lock(capture_->mutex);
    capture_->quit = true;
    const auto timeout = std::chrono::duration<double>(config_.camera_join_timeout_s);
    finished = capture_->finished_cv.wait_for(lock, timeout, [this] { return capture_->finished; });
    lock.unlock();
    if (finished) {
      capture_thread_.join();
    } else {
      capture_thread_.detach();
      camera_abandoned_ = true;
    }
  }
  const int rc = kb_captureStop();  // STREAMOFF: also wakes a read the driver still holds
  if (rc != 0) log("kb_captureStop failed with code " + std::to_string(rc));
  if (!finished) {
    // The thread may still be inside kb_frameRead: releasing would unmap its buffers.
    log("camera: kb_frameRead did not return within " +
        std::to_string(config_.camera_join_timeout_s) + " s; left its thread, camera not released");
    return;
  }
  kb_camera_release();
}

void KheperaRobot::safe_stop() {
  std::lock_guard<std::mutex> lock(dev_mutex_);
  if (stopped_.exchange(true)) return;
  // Every step runs even if the one before failed: the dsPIC may take the next.
  bool wheels_stopped = dspic_ok_locked("kh4_set_speed(0, 0)", kh4_set_speed(0, 0, dev_));
  for (int i = 0; i < config_.stop_retries && !wheels_stopped; ++i) {
    std::this_thread::sleep_for(std::chrono::duration<double>(config_.stop_retry_interval_s));
    wheels_stopped = dspic_ok_locked("kh4_set_speed(0, 0)", kh4_set_speed(0, 0, dev_));
  }
  if (!wheels_stopped)
    log("safe stop: the dsPIC never took speed 0: the wheels may still turn at the last speed");
  dspic_ok_locked("kh4_SetMode(kh4RegIdle)", kh4_SetMode(kh4RegIdle, dev_));
  dspic_ok_locked("kh4_SetRGBLeds(off)", kh4_SetRGBLeds(0, 0, 0, 0, 0, 0, 0, 0, 0, dev_));
  stop_camera_locked();
  stop_done_ = true;
}

bool KheperaRobot::dspic_ok_locked(const char* call, int rc) {
  if (rc == 0) {
    consecutive_i2c_failures_ = 0;
    return true;
  }
  ++i2c_failures_;
  ++consecutive_i2c_failures_;
  log(std::string(call) + " failed with " + kh4_error_name(rc) + " (" +
      std::to_string(consecutive_i2c_failures_) + " in a row)");
  if (consecutive_i2c_failures_ >= config_.max_consecutive_i2c_failures && !i2c_tripped_ &&
      !stopped_) {
    i2c_tripped_ = true;
    log("I2C: " + std::to_string(consecutive_i2c_failures_) +
        " dsPIC calls failed in a row; safe stop");
  }
  return false;
}

void KheperaRobot::stop_if_i2c_tripped() {
  if (i2c_tripped_ && !stopped_) safe_stop();
}

void KheperaRobot::log(const std::string& line) {
  if (log_) {
    log_(line);
  } else {
    std::fprintf(stderr, "khepera: %s\n", line.c_str());
  }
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
  bool ok;
  {
    std::lock_guard<std::mutex> lock(dev_mutex_);
    ok = dspic_ok_locked("kh4_battery_status", kh4_battery_status(buf, dev_));
  }
  stop_if_i2c_tripped();
  if (ok) *out = decode_battery_buffer(buf);
  return ok;
}

std::array<std::uint16_t, 4> KheperaRobot::ground_ir() const {
  std::lock_guard<std::mutex> lock(dev_mutex_);
  return ground_;
}

double KheperaRobot::camera_frame_age_s(double now_s) {
  return now_s - camera_.latest().stamp_s;
}

double KheperaRobot::camera_stall_age_s() const {
  return (2 * kFramesPerRead + 1) * config_.camera_frame_period_s;
}

long KheperaRobot::camera_read_failures() const {
  if (!capture_) return 0;
  std::lock_guard<std::mutex> lock(capture_->mutex);
  return capture_->read_failures;
}

void KheperaRobot::KhWheels::set_speeds(double left_mps, double right_mps) {
  {
    std::lock_guard<std::mutex> lock(r_->dev_mutex_);
    if (r_->stopped_) return;
    r_->dspic_ok_locked("kh4_set_speed", kh4_set_speed(kh4_units_from_mps(left_mps),
                                                       kh4_units_from_mps(right_mps), r_->dev_));
  }
  r_->stop_if_i2c_tripped();
}

IrReadings KheperaRobot::KhIr::read() {
  char buf[24];
  std::memset(buf, 0, sizeof buf);
  const double now_s = r_->clock_();
  IrReadings out;
  {
    std::lock_guard<std::mutex> lock(r_->dev_mutex_);
    if (r_->stopped_) return r_->last_ir_;
    if (!r_->dspic_ok_locked("kh4_proximity_ir", kh4_proximity_ir(buf, r_->dev_))) {
      // Keep the last good values (and their stamp): zeros would read as "nothing near" and
      // would overwrite the ground baseline.
      ++r_->ir_failures_;
      out = r_->last_ir_;
    } else {
      const std::array<std::uint16_t, 12> v = decode_ir_buffer(buf);
      for (int i = 0; i < IrReadings::kCount; ++i) r_->last_ir_.value[i] = v[i];
      for (int i = 0; i < 4; ++i) r_->ground_[i] = v[8 + i];
      r_->last_ir_.stamp_s = now_s;
      out = r_->last_ir_;
    }
  }
  r_->stop_if_i2c_tripped();
  return out;
}

const ImageRgb& KheperaRobot::KhCamera::latest() {
  if (!r_->capture_) return r_->front_;
  Capture& c = *r_->capture_;
  std::lock_guard<std::mutex> lock(c.mutex);
  if (c.back.seq != r_->front_.seq) {
    r_->front_.rgb = c.back.rgb;
    r_->front_.stamp_s = c.back.stamp_s;
    r_->front_.seq = c.back.seq;
  }
  return r_->front_;
}

void KheperaRobot::KhLed::set(Rgb8 c) {
  {
    std::lock_guard<std::mutex> lock(r_->dev_mutex_);
    if (r_->stopped_) return;
    const char red = as_char(led_level_from_8bit(c.r)), green = as_char(led_level_from_8bit(c.g)),
               blue = as_char(led_level_from_8bit(c.b));
    // All three top LEDs show the marker colour: the Observer sees whichever is not occluded.
    r_->dspic_ok_locked("kh4_SetRGBLeds", kh4_SetRGBLeds(red, green, blue, red, green, blue, red,
                                                         green, blue, r_->dev_));
  }
  r_->stop_if_i2c_tripped();
}

}  // namespace khepera
}  // namespace coop
