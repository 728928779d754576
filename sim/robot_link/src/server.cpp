#include "coop/robot_link/server.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <list>
#include <stdexcept>
#include <thread>

#include "coop/khepera_sim/protocol.hpp"
#include "coop/platform/units.hpp"

namespace coop::robot_link {
namespace ks = coop::khepera_sim;
using ks::Op;

namespace {

// Ground IR sensors over the lab floor (not used by the behaviours; a steady plausible value).
constexpr std::uint16_t kGroundIr = 700;
// libkhepera's kb_frameRead reads three frames and keeps the last.
constexpr double kFramesPerRead = 3.0;

void put_le16(std::vector<std::uint8_t>& b, std::size_t at, int v) {
  b[at] = static_cast<std::uint8_t>(v & 0xFF);
  b[at + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
}

int clamp_units(int u) {
  return std::clamp(u, -kKh4MaxSpeedUnits, kKh4MaxSpeedUnits);
}

// The LEDs' six bits per channel back to eight.
std::uint8_t led_8bit(int six_bits) {
  return static_cast<std::uint8_t>(std::clamp(six_bits, 0, 63) * 255 / 63);
}

bool is_dspic_op(Op op) {
  return op == Op::kSetSpeed || op == Op::kSetMode || op == Op::kSetProfile || op == Op::kSetLeds ||
         op == Op::kReadIr || op == Op::kBattery;
}

bool is_read_op(Op op) {
  return op == Op::kReadIr || op == Op::kBattery;
}

}  // namespace

std::vector<std::uint8_t> encode_ir_buffer(const IrReadings& ring, std::uint16_t ground) {
  std::vector<std::uint8_t> b(24, 0);
  for (int i = 0; i < IrReadings::kCount; ++i) put_le16(b, 2 * i, ring.value[i]);
  for (int i = 8; i < 12; ++i) put_le16(b, 2 * i, ground);
  return b;
}

std::vector<std::uint8_t> simulated_battery_buffer() {
  // K-Team's scale factors (see decode_battery_buffer): 1.6 mAh, 0.07813 mA, 0.003906 °C,
  // 9.76 mV per count.
  std::vector<std::uint8_t> b(12, 0);
  put_le16(b, 1, 625);             // 1000 mAh remaining
  b[3] = 80;                       // %
  put_le16(b, 4, -2560 & 0xFFFF);  // −0.2 A (discharging)
  put_le16(b, 8, 7680);            // 30 °C
  put_le16(b, 10, 758);            // 7.4 V
  return b;
}

double frame_read_due_s(double now_s, double eye_rate_hz) {
  const double sensor_hz = kFramesPerRead * eye_rate_hz;
  const double k = std::floor(now_s * sensor_hz + 1e-9);
  return (k + kFramesPerRead) / sensor_hz;
}

struct RobotLinkServer::Impl {
  struct Robot {
    bool dspic = false, camera = false;
    bool idle = false;
    int left = 0, right = 0;
    bool capturing = false;
    RobotLinkCounters counters;
  };
  struct Conn {
    int fd = -1;
    int robot = -1;
    ks::Channel channel = ks::Channel::kDsPic;
    std::vector<std::uint8_t> in;
    bool frame_pending = false;
    double frame_due_s = 0.0;
  };

  sim::World& world;
  EyeFn eye;
  LibraryFaults faults;
  int listen_fd = -1;
  // Guards the world and everything below (the server thread and the owner share them).
  mutable std::mutex mutex;
  std::vector<Robot> robots;
  std::list<Conn> conns;  // a list: the owner's frame replies never see a moved Conn
  bool stall_used = false;
  bool draining = false;
  ImageRgb frame;
  std::atomic<bool> quit{false};
  std::thread thread;

  Impl(sim::World& w, EyeFn e, LibraryFaults f)
      : world(w), eye(std::move(e)), faults(f), robots(static_cast<std::size_t>(w.robot_count())) {}

  ~Impl() {
    quit = true;
    if (thread.joinable()) thread.join();
    for (Conn& c : conns) ::close(c.fd);
    if (listen_fd >= 0) ::close(listen_fd);
  }

  // The server thread: waits for requests (waking every 20 ms to see `quit`) and answers them.
  void run() {
    while (!quit) {
      std::vector<pollfd> fds;
      std::vector<Conn*> order;
      {
        std::lock_guard<std::mutex> lock(mutex);
        fds.push_back(pollfd{listen_fd, POLLIN, 0});
        for (Conn& c : conns) {
          fds.push_back(pollfd{c.fd, POLLIN, 0});
          order.push_back(&c);
        }
      }
      const int n = ::poll(fds.data(), fds.size(), 20);
      if (n <= 0) continue;  // timeout or EINTR
      std::lock_guard<std::mutex> lock(mutex);
      for (std::size_t i = 1; i < fds.size(); ++i)
        if (fds[i].revents != 0 && order[i - 1]->fd >= 0) read_from(*order[i - 1], draining);
      conns.remove_if([](const Conn& c) { return c.fd < 0; });
      if (fds[0].revents != 0) accept_new();
    }
  }

  void reply(Conn& c, std::int32_t status, const void* data = nullptr, std::size_t size = 0) {
    ks::ReplyHeader h{status, static_cast<std::uint32_t>(size)};
    // Blocking sends: a reply is at most one frame, the socket buffer holds it.
    bool ok = ::send(c.fd, &h, sizeof h, MSG_NOSIGNAL) == static_cast<ssize_t>(sizeof h);
    const auto* p = static_cast<const std::uint8_t*>(data);
    while (ok && size > 0) {
      const ssize_t n = ::send(c.fd, p, size, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      ok = n > 0;
      if (ok) {
        p += n;
        size -= static_cast<std::size_t>(n);
      }
    }
    if (!ok) drop(c);
  }

  void drop(Conn& c) {
    if (c.fd >= 0) ::close(c.fd);
    c.fd = -1;
  }

  bool i2c_failing(double now) const {
    return faults.i2c_fail_start_s >= 0.0 && now >= faults.i2c_fail_start_s &&
           now < faults.i2c_fail_start_s + faults.i2c_fail_duration_s;
  }

  void apply_wheels(int i) {
    const Robot& r = robots[static_cast<std::size_t>(i)];
    if (r.idle)
      world.set_wheel_speeds(i, 0.0, 0.0);
    else
      world.set_wheel_speeds(i, mps_from_kh4_units(r.left), mps_from_kh4_units(r.right));
  }

  void hello(Conn& c, const ks::Request& q) {
    const int index = q.arg[0];
    const int channel = q.arg[1];
    if (c.robot >= 0 || index < 0 || index >= static_cast<int>(robots.size()) ||
        (channel != 0 && channel != 1)) {
      reply(c, -1);
      drop(c);
      return;
    }
    c.robot = index;
    c.channel = static_cast<ks::Channel>(channel);
    Robot& r = robots[static_cast<std::size_t>(index)];
    (c.channel == ks::Channel::kDsPic ? r.dspic : r.camera) = true;
    reply(c, 0);
  }

  void dspic(Conn& c, Robot& r, const ks::Request& q) {
    const double now = world.time_s();
    if (i2c_failing(now)) {
      ++r.counters.i2c_errors;
      reply(c, is_read_op(q.op) ? ks::kErrorReceive : ks::kErrorSend);
      return;
    }
    switch (q.op) {
      case Op::kSetSpeed:
        r.left = clamp_units(q.arg[0]);
        r.right = clamp_units(q.arg[1]);
        apply_wheels(c.robot);
        reply(c, 0);
        break;
      case Op::kSetMode:
        r.idle = q.arg[0] == 0;  // kh4RegIdle: motors off
        apply_wheels(c.robot);
        reply(c, 0);
        break;
      case Op::kSetProfile:  // the world's drive models the ramp (docs/physics.md)
        reply(c, 0);
        break;
      case Op::kSetLeds:
        world.set_top_led(c.robot,
                          Rgb8{led_8bit(q.arg[0]), led_8bit(q.arg[1]), led_8bit(q.arg[2])});
        reply(c, 0);
        break;
      case Op::kReadIr: {
        const auto b = encode_ir_buffer(world.read_ir(c.robot), kGroundIr);
        reply(c, 0, b.data(), b.size());
        break;
      }
      case Op::kBattery: {
        const auto b = simulated_battery_buffer();
        reply(c, 0, b.data(), b.size());
        break;
      }
      default:
        break;
    }
  }

  void camera(Conn& c, Robot& r, const ks::Request& q, bool draining) {
    const auto& eye_cfg = world.scenario().eye;
    switch (q.op) {
      case Op::kCameraInit: {
        const std::int32_t size[2] = {eye_cfg.width_px, eye_cfg.height_px};
        // libkhepera's 1–3: it adjusted the width (1), the height (2) or both.
        const int code = (q.arg[0] != size[0] ? 1 : 0) | (q.arg[1] != size[1] ? 2 : 0);
        reply(c, code, size, sizeof size);
        break;
      }
      case Op::kCaptureStart:
        r.capturing = true;
        reply(c, 0);
        break;
      case Op::kCaptureStop:
        r.capturing = false;
        reply(c, 0);
        break;
      case Op::kCameraRelease:
        r.capturing = false;
        reply(c, 0);
        break;
      case Op::kFrameRead: {
        // Shutting down: the stream has stopped (the backend's capture thread retries after
        // 10 ms until it is told to quit), so no frame is rendered for nobody.
        if (!r.capturing || draining) {
          reply(c, ks::kFrameReadError);
          break;
        }
        const double now = world.time_s();
        c.frame_pending = true;
        c.frame_due_s = frame_read_due_s(now, eye_cfg.rate_hz);
        if (!stall_used && faults.frame_stall_start_s >= 0.0 && now >= faults.frame_stall_start_s) {
          stall_used = true;
          c.frame_due_s += faults.frame_stall_duration_s;
        }
        break;
      }
      default:
        break;
    }
  }

  void send_frame(Conn& c) {
    c.frame_pending = false;
    eye(c.robot, frame);
    ++robots[static_cast<std::size_t>(c.robot)].counters.frames;
    reply(c, 0, frame.rgb.data(), frame.rgb.size());
  }

  void handle(Conn& c, const ks::Request& q, bool draining) {
    if (q.op == Op::kHello) return hello(c, q);
    if (c.robot < 0) return drop(c);  // no hello: not one of ours
    Robot& r = robots[static_cast<std::size_t>(c.robot)];
    ++r.counters.requests;
    const bool want_dspic = c.channel == ks::Channel::kDsPic;
    if (is_dspic_op(q.op) != want_dspic ||
        (!want_dspic && (q.op < Op::kCameraInit || q.op > Op::kCameraRelease))) {
      ++r.counters.bad_requests;
      reply(c, want_dspic ? ks::kErrorSend : ks::kFrameReadError);
      return;
    }
    if (want_dspic)
      dspic(c, r, q);
    else
      camera(c, r, q, draining);
  }

  void read_from(Conn& c, bool draining) {
    std::uint8_t buf[4096];
    for (;;) {
      const ssize_t n = ::recv(c.fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      if (n <= 0) return drop(c);  // the robot closed its end (or exited)
      c.in.insert(c.in.end(), buf, buf + n);
    }
    std::size_t used = 0;
    while (c.fd >= 0 && c.in.size() - used >= sizeof(ks::Request)) {
      ks::Request q;
      std::memcpy(&q, c.in.data() + used, sizeof q);
      used += sizeof q;
      handle(c, q, draining);
    }
    c.in.erase(c.in.begin(), c.in.begin() + static_cast<std::ptrdiff_t>(used));
  }

  void accept_new() {
    for (;;) {
      const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd < 0) return;
      Conn c;
      c.fd = fd;
      conns.push_back(std::move(c));
    }
  }
};

RobotLinkServer::RobotLinkServer(const std::string& socket_path, sim::World& world, EyeFn eye,
                                 LibraryFaults faults)
    : impl_(std::make_unique<Impl>(world, std::move(eye), faults)), path_(socket_path) {
  sockaddr_un addr;
  std::memset(&addr, 0, sizeof addr);
  addr.sun_family = AF_UNIX;
  if (socket_path.size() >= sizeof addr.sun_path)
    throw std::runtime_error(socket_path + ": socket path too long (max " +
                             std::to_string(sizeof addr.sun_path - 1) + " bytes)");
  std::strcpy(addr.sun_path, socket_path.c_str());
  ::unlink(socket_path.c_str());
  impl_->listen_fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (impl_->listen_fd < 0 ||
      ::bind(impl_->listen_fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(impl_->listen_fd, 16) != 0)
    throw std::runtime_error(socket_path + ": cannot listen: " + std::strerror(errno));
  impl_->thread = std::thread([m = impl_.get()] { m->run(); });
}

RobotLinkServer::~RobotLinkServer() {
  impl_.reset();
  ::unlink(path_.c_str());
}

std::mutex& RobotLinkServer::world_mutex() {
  return impl_->mutex;
}

void RobotLinkServer::set_draining() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->draining = true;
}

void RobotLinkServer::release_due_frames() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const double now = impl_->world.time_s();
  const bool draining = impl_->draining;
  for (Impl::Conn& c : impl_->conns) {
    if (c.fd < 0 || !c.frame_pending || (!draining && now + 1e-9 < c.frame_due_s)) continue;
    if (draining) {
      c.frame_pending = false;
      impl_->reply(c, ks::kFrameReadError);
    } else {
      impl_->send_frame(c);
    }
  }
}

bool RobotLinkServer::connected(int index, bool camera) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const Impl::Robot& r = impl_->robots.at(static_cast<std::size_t>(index));
  return r.dspic && (!camera || r.camera);
}

RobotLinkCounters RobotLinkServer::counters(int index) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->robots.at(static_cast<std::size_t>(index)).counters;
}

}  // namespace coop::robot_link
