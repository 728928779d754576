// The libkhepera test double: records every call, returns what the test scripted. Thread-safe
// (the backend's camera thread reads frames while the control thread drives the wheels).
#include <khepera/khepera.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>
#include <thread>

#include "fake_control.hpp"

struct knet_dev_s {
  int unused;
};

namespace fake_khepera {
namespace {

std::mutex mutex;
Script the_script;
std::vector<std::string> log;
int frames = 0;
knet_dev_s dsPic;
unsigned camera_w = 0, camera_h = 0;

template <typename... Args>
void record(const char* name, Args... args) {
  std::ostringstream s;
  s << name << "(";
  const char* sep = "";
  (void)sep;
  using expand = int[];
  (void)expand{0, ((s << sep << args), sep = ",", 0)...};
  s << ")";
  std::lock_guard<std::mutex> lock(mutex);
  log.push_back(s.str());
  if (const char* path = std::getenv("FAKE_LIBKHEPERA_LOG")) {
    if (std::FILE* f = std::fopen(path, "a")) {
      std::fprintf(f, "%s\n", s.str().c_str());
      std::fclose(f);
    }
  }
}

}  // namespace

void reset() {
  std::lock_guard<std::mutex> lock(mutex);
  the_script = Script();
  log.clear();
  frames = 0;
}

Script& script() {
  return the_script;
}

std::vector<std::string> calls() {
  std::lock_guard<std::mutex> lock(mutex);
  return log;
}

std::vector<std::string> calls_starting(const std::string& prefix) {
  std::vector<std::string> out;
  for (const std::string& c : calls()) {
    if (c.compare(0, prefix.size(), prefix) == 0) out.push_back(c);
  }
  return out;
}

int frames_read() {
  std::lock_guard<std::mutex> lock(mutex);
  return frames;
}

}  // namespace fake_khepera

using fake_khepera::record;
using fake_khepera::the_script;

extern "C" {

int kh4_init(int argc, char* argv[]) {
  (void)argv;
  record("kh4_init", argc);
  return the_script.init_result;
}

knet_dev_t* knet_open(const char* device, int preferred_bus, int argc, char* argv[]) {
  record("knet_open", device, preferred_bus, argc, argv == NULL ? "NULL" : "argv");
  return the_script.open_fails ? NULL : &fake_khepera::dsPic;
}

void knet_close(knet_dev_t* dev) {
  record("knet_close", dev == &fake_khepera::dsPic);
}

int kh4_battery_status(char* out, knet_dev_t* dev) {
  (void)dev;
  record("kh4_battery_status");
  std::memcpy(out, the_script.battery.data(), the_script.battery.size());
  return 0;
}

int kh4_SetRGBLeds(char lr, char lg, char lb, char rr, char rg, char rb, char br, char bg, char bb,
                   knet_dev_t* dev) {
  (void)dev;
  record("kh4_SetRGBLeds", int(lr), int(lg), int(lb), int(rr), int(rg), int(rb), int(br), int(bg),
         int(bb));
  return 0;
}

int kh4_SetMode(int mode, knet_dev_t* dev) {
  (void)dev;
  record("kh4_SetMode", mode);
  return 0;
}

int kh4_SetSpeedProfile(char acc_inc, char acc_div, char min_acc, char min_dec, int max_speed,
                        knet_dev_t* dev) {
  (void)dev;
  record("kh4_SetSpeedProfile", int(acc_inc), int(acc_div), int(min_acc), int(min_dec), max_speed);
  return 0;
}

int kh4_set_speed(int left, int right, knet_dev_t* dev) {
  (void)dev;
  record("kh4_set_speed", left, right);
  return 0;
}

int kh4_proximity_ir(char* out, knet_dev_t* dev) {
  (void)dev;
  record("kh4_proximity_ir");
  std::memcpy(out, the_script.ir.data(), 24);
  return 24;
}

int kb_camera_init(unsigned int* width, unsigned int* height) {
  record("kb_camera_init", *width, *height);
  if (the_script.camera_init_result > 0) {
    *width = the_script.camera_width;
    *height = the_script.camera_height;
  }
  fake_khepera::camera_w = *width;
  fake_khepera::camera_h = *height;
  return the_script.camera_init_result;
}

void kb_camera_release(void) {
  record("kb_camera_release");
}
int kb_captureStart(void) {
  record("kb_captureStart");
  return 0;
}
int kb_captureStop(void) {
  record("kb_captureStop");
  return 0;
}

int kb_frameRead(unsigned char* output) {
  std::this_thread::sleep_for(std::chrono::microseconds(the_script.frame_sleep_us));
  int n;
  {
    std::lock_guard<std::mutex> lock(fake_khepera::mutex);
    n = ++fake_khepera::frames;
  }
  // A frame whose first byte is its number: tests can tell frames apart.
  const std::size_t size = std::size_t(fake_khepera::camera_w) * fake_khepera::camera_h * 3;
  std::memset(output, 0x40, size);
  if (size > 0) output[0] = static_cast<unsigned char>(n);
  return 0;
}

}  // extern "C"
