// The libkhepera test double: records every call, returns what the test scripted, fails as the
// real library fails (fake_faults.hpp). Thread-safe (the backend's camera thread reads frames
// while the control thread drives the wheels).
#include <khepera/khepera.h>

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "fake_control.hpp"
#include "fake_faults.hpp"

struct knet_dev_s {
  int unused;
};

// In every program linked with the double, even one whose build believes it has K-Team's
// library (the mock SDK): coop-flash refuses a binary that contains this.
extern "C" const char fake_libkhepera_marker[] = "libkhepera TEST DOUBLE: not for a robot";

#ifdef FAKE_LIBKHEPERA_SDK_DEPS
// The mock SDK's libkhepera.a (tools/test-sdk-layout.sh) needs libv4l2 and libjpeg as K-Team's
// does: its camera code calls them. Referenced, never called.
extern "C" int v4l2_ioctl(int fd, unsigned long request, ...);
extern "C" void* v4l2_mmap(void* start, std::size_t length, int prot, int flags, int fd,
                           std::int64_t offset);
extern "C" struct jpeg_error_mgr* jpeg_std_error(struct jpeg_error_mgr* err);
void* volatile fake_libkhepera_sdk_deps[] = {reinterpret_cast<void*>(&v4l2_ioctl),
                                             reinterpret_cast<void*>(&v4l2_mmap),
                                             reinterpret_cast<void*>(&jpeg_std_error)};
#endif

namespace fake_khepera {
namespace {

struct Fault {
  int code = 0;
  int times = 0;  // failures left; kForever: all
  int skip = 0;   // good calls before the failures
};

// Never destroyed: a capture thread the backend left blocked in kb_frameRead may still use it
// while the program exits.
struct State {
  std::mutex mutex;
  std::condition_variable unblock;
  Script script;
  std::vector<std::string> log;
  int frames = 0;
  knet_dev_s dsPic{};
  unsigned camera_w = 0, camera_h = 0;
  std::array<Fault, static_cast<std::size_t>(Fn::kCount)> faults{};
  long block_ms = 0;  // 0: no blocking; kForever: until released
  int blocked = 0;
  std::uint64_t release_generation = 0;
};

State& state() {
  static State* s = new State;
  return *s;
}

// A whole program's faults come from the environment, applied at its first call (kh4_init).
void apply_environment_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    const char* spec = std::getenv("FAKE_LIBKHEPERA_FAULTS");
    if (spec == nullptr) return;
    try {
      apply_fault_spec(spec);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fake libkhepera: FAKE_LIBKHEPERA_FAULTS: %s\n", e.what());
      std::exit(2);
    }
  });
}

template <typename... Args>
void record(const char* name, Args... args) {
  std::ostringstream s;
  s << name << "(";
  const char* sep = "";
  (void)sep;
  using expand = int[];
  (void)expand{0, ((s << sep << args), sep = ",", 0)...};
  s << ")";
  State& st = state();
  std::lock_guard<std::mutex> lock(st.mutex);
  st.log.push_back(s.str());
  if (const char* path = std::getenv("FAKE_LIBKHEPERA_LOG")) {
    if (std::FILE* f = std::fopen(path, "a")) {
      std::fprintf(f, "%s\n", s.str().c_str());
      std::fclose(f);
    }
  }
}

// The injected result of this call of `fn` (0: do the real work).
int injected(Fn fn) {
  State& st = state();
  std::lock_guard<std::mutex> lock(st.mutex);
  Fault& f = st.faults[static_cast<std::size_t>(fn)];
  if (f.times == 0) return 0;
  if (f.skip > 0) {
    --f.skip;
    return 0;
  }
  if (f.times > 0) --f.times;
  return f.code;
}

Fn parse_fn(const std::string& name) {
  static const char* const names[] = {"kh4_init",           "knet_open",      "kh4_SetSpeedProfile",
                                      "kh4_SetMode",        "kh4_set_speed",  "kh4_proximity_ir",
                                      "kh4_battery_status", "kh4_SetRGBLeds", "kb_camera_init",
                                      "kb_captureStart",    "kb_captureStop", "kb_frameRead"};
  for (int i = 0; i < static_cast<int>(Fn::kCount); ++i) {
    if (name == names[i]) return static_cast<Fn>(i);
  }
  throw std::invalid_argument("unknown function '" + name + "'");
}

void apply_entry(const std::string& entry) {
  const std::size_t eq = entry.find('=');
  if (eq == std::string::npos) throw std::invalid_argument("'" + entry + "': want NAME=VALUE");
  const Fn fn = parse_fn(entry.substr(0, eq));
  const std::string value = entry.substr(eq + 1);
  if (fn == Fn::kb_frameRead && value.compare(0, 4, "hang") == 0) {
    block_frame_read(value.size() > 5 ? std::stol(value.substr(5)) : kForever);
    return;
  }
  std::size_t used = 0;
  const int code = std::stoi(value, &used);
  int times = kForever, after = 0;
  if (used < value.size() && value[used] == 'x') times = std::stoi(value.substr(used + 1), &used);
  const std::size_t at = value.find('@');
  if (at != std::string::npos) after = std::stoi(value.substr(at + 1));
  fail(fn, code, times, after);
}

}  // namespace

void reset() {
  State& st = state();
  release_blocked_reads();
  std::lock_guard<std::mutex> lock(st.mutex);
  st.script = Script();
  st.log.clear();
  st.frames = 0;
  st.faults.fill(Fault());
}

Script& script() {
  return state().script;
}

std::vector<std::string> calls() {
  State& st = state();
  std::lock_guard<std::mutex> lock(st.mutex);
  return st.log;
}

std::vector<std::string> calls_starting(const std::string& prefix) {
  std::vector<std::string> out;
  for (const std::string& c : calls()) {
    if (c.compare(0, prefix.size(), prefix) == 0) out.push_back(c);
  }
  return out;
}

int frames_read() {
  State& st = state();
  std::lock_guard<std::mutex> lock(st.mutex);
  return st.frames;
}

void fail(Fn fn, int code, int times, int after_good_calls) {
  State& st = state();
  std::lock_guard<std::mutex> lock(st.mutex);
  Fault& f = st.faults[static_cast<std::size_t>(fn)];
  f.code = code;
  f.times = code == 0 ? 0 : times;
  f.skip = after_good_calls;
}

void block_frame_read(long block_ms) {
  State& st = state();
  std::lock_guard<std::mutex> lock(st.mutex);
  st.block_ms = block_ms;
}

void release_blocked_reads() {
  State& st = state();
  {
    std::lock_guard<std::mutex> lock(st.mutex);
    st.block_ms = 0;
    ++st.release_generation;
  }
  st.unblock.notify_all();
}

int blocked_reads() {
  State& st = state();
  std::lock_guard<std::mutex> lock(st.mutex);
  return st.blocked;
}

void clear_faults() {
  release_blocked_reads();
  State& st = state();
  std::lock_guard<std::mutex> lock(st.mutex);
  st.faults.fill(Fault());
}

void apply_fault_spec(const std::string& spec) {
  std::istringstream in(spec);
  std::string entry;
  while (std::getline(in, entry, ',')) {
    if (entry.empty()) continue;
    try {
      apply_entry(entry);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("bad entry '" + entry + "': " + e.what());
    } catch (const std::out_of_range&) {
      throw std::invalid_argument("bad entry '" + entry + "': number out of range");
    }
  }
}

}  // namespace fake_khepera

using fake_khepera::apply_environment_once;
using fake_khepera::Fn;
using fake_khepera::injected;
using fake_khepera::record;
using fake_khepera::state;

namespace {

// kb_frameRead's blocking: the test's hang, until it ends or the test releases it.
void maybe_block() {
  fake_khepera::State& st = state();
  std::unique_lock<std::mutex> lock(st.mutex);
  if (st.block_ms == 0) return;
  const std::uint64_t generation = st.release_generation;
  const auto released = [&] { return st.release_generation != generation; };
  ++st.blocked;
  if (st.block_ms == fake_khepera::kForever) {
    st.unblock.wait(lock, released);
  } else {
    st.unblock.wait_for(lock, std::chrono::milliseconds(st.block_ms), released);
  }
  --st.blocked;
}

}  // namespace

extern "C" {

int kh4_init(int argc, char* argv[]) {
  (void)argv;
  apply_environment_once();
  record("kh4_init", argc);
  return injected(Fn::kh4_init);
}

knet_dev_t* knet_open(const char* device, int preferred_bus, int argc, char* argv[]) {
  record("knet_open", device, preferred_bus, argc, argv == NULL ? "NULL" : "argv");
  return injected(Fn::knet_open) != 0 ? NULL : &state().dsPic;
}

void knet_close(knet_dev_t* dev) {
  record("knet_close", dev == &state().dsPic);
}

int kh4_battery_status(char* out, knet_dev_t* dev) {
  record("kh4_battery_status");
  if (dev == NULL) return fake_khepera::kNoHandle;
  if (const int rc = injected(Fn::kh4_battery_status)) return rc;
  std::memcpy(out, state().script.battery.data(), state().script.battery.size());
  return 0;
}

int kh4_SetRGBLeds(char lr, char lg, char lb, char rr, char rg, char rb, char br, char bg, char bb,
                   knet_dev_t* dev) {
  record("kh4_SetRGBLeds", int(lr), int(lg), int(lb), int(rr), int(rg), int(rb), int(br), int(bg),
         int(bb));
  return dev == NULL ? fake_khepera::kNoHandle : injected(Fn::kh4_SetRGBLeds);
}

int kh4_SetMode(int mode, knet_dev_t* dev) {
  record("kh4_SetMode", mode);
  return dev == NULL ? fake_khepera::kNoHandle : injected(Fn::kh4_SetMode);
}

int kh4_SetSpeedProfile(char acc_inc, char acc_div, char min_acc, char min_dec, int max_speed,
                        knet_dev_t* dev) {
  record("kh4_SetSpeedProfile", int(acc_inc), int(acc_div), int(min_acc), int(min_dec), max_speed);
  return dev == NULL ? fake_khepera::kNoHandle : injected(Fn::kh4_SetSpeedProfile);
}

int kh4_set_speed(int left, int right, knet_dev_t* dev) {
  record("kh4_set_speed", left, right);
  return dev == NULL ? fake_khepera::kNoHandle : injected(Fn::kh4_set_speed);
}

// K-Team's returns kh4_getcommand's 0 on success (not the 24 its comment promises).
int kh4_proximity_ir(char* out, knet_dev_t* dev) {
  record("kh4_proximity_ir");
  if (dev == NULL) return fake_khepera::kNoHandle;
  if (const int rc = injected(Fn::kh4_proximity_ir)) return rc;
  std::memcpy(out, state().script.ir.data(), 24);
  return 0;
}

int kb_camera_init(unsigned int* width, unsigned int* height) {
  record("kb_camera_init", *width, *height);
  const int rc = injected(Fn::kb_camera_init);
  fake_khepera::State& st = state();
  if (rc != 0) {  // K-Team's writes back the size it set whenever deviceInit returns non-zero
    *width = st.script.camera_width;
    *height = st.script.camera_height;
  }
  std::lock_guard<std::mutex> lock(st.mutex);
  st.camera_w = *width;
  st.camera_h = *height;
  return rc;
}

void kb_camera_release(void) {
  record("kb_camera_release");
}
int kb_captureStart(void) {
  record("kb_captureStart");
  return injected(Fn::kb_captureStart);
}
int kb_captureStop(void) {
  record("kb_captureStop");
  return injected(Fn::kb_captureStop);
}

int kb_frameRead(unsigned char* output) {
  maybe_block();
  int sleep_us;
  {
    std::lock_guard<std::mutex> lock(state().mutex);  // a thread left behind outlives its test
    sleep_us = state().script.frame_sleep_us;
  }
  std::this_thread::sleep_for(std::chrono::microseconds(sleep_us));
  if (const int rc = injected(Fn::kb_frameRead)) return rc;
  fake_khepera::State& st = state();
  int n;
  std::size_t size;
  {
    std::lock_guard<std::mutex> lock(st.mutex);
    n = ++st.frames;
    size = std::size_t(st.camera_w) * st.camera_h * 3;
  }
  // A frame whose first byte is its number: tests can tell frames apart.
  std::memset(output, 0x40, size);
  if (size > 0) output[0] = static_cast<unsigned char>(n);
  return 0;
}

}  // extern "C"
