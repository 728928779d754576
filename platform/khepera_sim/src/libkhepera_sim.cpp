// A libkhepera 2.1 that is the simulator: every call the Khepera backend makes is carried over a
// Unix socket to the simulator process that owns the world (coop run --robots-external). C++14.
//
// Return codes follow K-Team's library: 0 on success, the positive I2C codes (+55 receive, +56
// send, +58 no device) for dsPIC calls, −1 from kh4_init, negative codes from the camera. Timing
// follows it too: kb_frameRead reads three frames and keeps the last, so the simulator answers
// it about three frame periods later. I2C calls answer at once (the real ones take a few
// hundred microseconds; nothing in the backend depends on that).
#include <khepera/khepera.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <mutex>
#include <string>
#include <vector>

#include "coop/khepera_sim/protocol.hpp"

struct knet_dev_s {
  int unused;
};

namespace {

using coop::khepera_sim::Channel;
using coop::khepera_sim::Op;
using coop::khepera_sim::ReplyHeader;
using coop::khepera_sim::Request;
namespace ks = coop::khepera_sim;

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::send(fd, p, size, MSG_NOSIGNAL);  // a dead simulator is not a SIGPIPE
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool read_all(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR) continue;  // the robot's SIGTERM handler interrupts reads
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// One connection to the simulator: requests on it are serialised, like transfers on one bus.
class Connection {
 public:
  // False (with a message on stderr) if the simulator cannot be reached.
  bool open(Channel channel) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fd_ >= 0) return true;
    const char* path = std::getenv(ks::kSocketEnv);
    const char* robot = std::getenv(ks::kRobotEnv);
    if (path == nullptr || robot == nullptr) {
      std::fprintf(stderr,
                   "libkhepera-sim: %s and %s are not set: this libkhepera is the simulator's "
                   "(platform/khepera_sim), start the program with coop run --robots-external\n",
                   ks::kSocketEnv, ks::kRobotEnv);
      return false;
    }
    sockaddr_un addr;
    std::memset(&addr, 0, sizeof addr);
    addr.sun_family = AF_UNIX;
    if (std::strlen(path) >= sizeof addr.sun_path) {
      std::fprintf(stderr, "libkhepera-sim: socket path too long: %s\n", path);
      return false;
    }
    std::strcpy(addr.sun_path, path);
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0 || ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      std::fprintf(stderr, "libkhepera-sim: cannot connect to the simulator at %s: %s\n", path,
                   std::strerror(errno));
      if (fd >= 0) ::close(fd);
      return false;
    }
    fd_ = fd;
    Request hello = request(Op::kHello, {std::atoi(robot), static_cast<int>(channel)});
    if (exchange_locked(hello, nullptr, 0) != 0) {
      std::fprintf(stderr, "libkhepera-sim: the simulator refused robot %s\n", robot);
      close_locked();
      return false;
    }
    return true;
  }

  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    close_locked();
  }

  bool is_open() {
    std::lock_guard<std::mutex> lock(mutex_);
    return fd_ >= 0;
  }

  // Sends `req`, waits for the reply; copies up to `out_size` payload bytes to `out`. Returns
  // the reply's status, or `lost` if there is no simulator (any more).
  int call(const Request& req, void* out, std::size_t out_size, int lost) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fd_ < 0) return lost;
    const int status = exchange_locked(req, out, out_size);
    return status == kLost ? lost : status;
  }

  static Request request(Op op, std::initializer_list<int> args) {
    Request r;
    std::memset(&r, 0, sizeof r);
    r.op = op;
    int i = 0;
    for (int a : args) r.arg[i++] = a;
    return r;
  }

 private:
  static constexpr int kLost = -1000;

  int exchange_locked(const Request& req, void* out, std::size_t out_size) {
    ReplyHeader h;
    if (!write_all(fd_, &req, sizeof req) || !read_all(fd_, &h, sizeof h) ||
        h.length > ks::kMaxPayloadBytes) {
      lost_locked();
      return kLost;
    }
    payload_.resize(h.length);
    if (h.length > 0 && !read_all(fd_, payload_.data(), h.length)) {
      lost_locked();
      return kLost;
    }
    // An error reply carries no payload: the caller's buffer is left as it was.
    if (out != nullptr && h.length > 0)
      std::memcpy(out, payload_.data(), std::min<std::size_t>(out_size, h.length));
    return h.status;
  }

  void lost_locked() {
    std::fprintf(stderr, "libkhepera-sim: lost the simulator\n");
    close_locked();
  }

  void close_locked() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  std::mutex mutex_;
  int fd_ = -1;
  std::vector<char> payload_;
};

Connection dspic;
Connection camera;
knet_dev_s the_dspic;
unsigned frame_bytes = 0;

int dspic_call(knet_dev_t* dev, Op op, std::initializer_list<int> args, void* out = nullptr,
               std::size_t out_size = 0) {
  if (dev == NULL) return ks::kErrorNoDevice;
  const bool reads = out != nullptr;
  return dspic.call(Connection::request(op, args), out, out_size,
                    reads ? ks::kErrorReceive : ks::kErrorSend);
}

}  // namespace

extern "C" {

int kh4_init(int, char*[]) {
  return dspic.open(Channel::kDsPic) ? 0 : -1;
}

knet_dev_t* knet_open(const char* device, int, int, char*[]) {
  if (device == NULL || std::strcmp(device, "Khepera4:dsPic") != 0 || !dspic.is_open()) return NULL;
  return &the_dspic;
}

void knet_close(knet_dev_t* dev) {
  if (dev == &the_dspic) dspic.close();
}

int kh4_battery_status(char* out, knet_dev_t* dev) {
  return dspic_call(dev, Op::kBattery, {}, out, 12);
}

int kh4_SetRGBLeds(char lr, char lg, char lb, char rr, char rg, char rb, char br, char bg, char bb,
                   knet_dev_t* dev) {
  return dspic_call(dev, Op::kSetLeds, {lr, lg, lb, rr, rg, rb, br, bg, bb});
}

int kh4_SetMode(int mode, knet_dev_t* dev) {
  return dspic_call(dev, Op::kSetMode, {mode});
}

int kh4_SetSpeedProfile(char acc_inc, char acc_div, char min_acc, char min_dec, int max_speed,
                        knet_dev_t* dev) {
  return dspic_call(dev, Op::kSetProfile, {acc_inc, acc_div, min_acc, min_dec, max_speed});
}

int kh4_set_speed(int left, int right, knet_dev_t* dev) {
  return dspic_call(dev, Op::kSetSpeed, {left, right});
}

int kh4_proximity_ir(char* out, knet_dev_t* dev) {
  return dspic_call(dev, Op::kReadIr, {}, out, 24);
}

int kb_camera_init(unsigned int* width, unsigned int* height) {
  if (width == NULL || height == NULL) return -EINVAL;
  if (!camera.open(Channel::kCamera)) return ks::kCameraMissing;
  std::int32_t size[2] = {0, 0};
  const int code = camera.call(
      Connection::request(Op::kCameraInit, {static_cast<int>(*width), static_cast<int>(*height)}),
      size, sizeof size, ks::kCameraMissing);
  if (code < 0) return code;
  *width = static_cast<unsigned>(size[0]);
  *height = static_cast<unsigned>(size[1]);
  frame_bytes = *width * *height * 3;
  return code;  // 1–3 when the simulated sensor's size differs from the one asked for
}

void kb_camera_release(void) {
  camera.call(Connection::request(Op::kCameraRelease, {}), nullptr, 0, 0);
  camera.close();
}

int kb_captureStart(void) {
  return camera.call(Connection::request(Op::kCaptureStart, {}), nullptr, 0, ks::kFrameReadError);
}

int kb_captureStop(void) {
  return camera.call(Connection::request(Op::kCaptureStop, {}), nullptr, 0, ks::kFrameReadError);
}

int kb_frameRead(unsigned char* output) {
  if (output == NULL) return ks::kFrameReadError;
  return camera.call(Connection::request(Op::kFrameRead, {}), output, frame_bytes,
                     ks::kFrameReadError);
}

}  // extern "C"
