// coop-robot: runs the behaviours on a Khepera IV at real time. C++14.
//
// Loads a robot file, opens the robot (libkhepera), the Observer feed and the peer link (UDP),
// and ticks coop::Controller at tick_hz with the monotonic clock until SIGINT/SIGTERM,
// duration_s, or the watchdog. Transitions go to the log file as they happen.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "coop/behaviors/controller.hpp"
#include "coop/khepera/khepera_robot.hpp"
#include "coop/khepera/stop_signal.hpp"
#include "coop/net/link.hpp"
#include "coop_args.hpp"
#include "coop_tool.hpp"
#include "robot_file.hpp"

namespace {

const char* kUsage =
    "usage: coop-robot [--check] ROBOT_FILE\n"
    "       coop-robot --help | --version\n"
    "\n"
    "Runs the cooperative box-pushing behaviours on this Khepera IV until SIGINT/SIGTERM\n"
    "(or duration_s), then stops safely: wheels 0, idle mode, LEDs off, camera released.\n"
    "A watchdog does the same if no control tick happens for watchdog_s (200 ms).\n"
    "  --check   only validate ROBOT_FILE and its key file, then exit\n"
    "Exit status: 0 normal stop, 1 runtime error, 2 bad robot file or usage, 3 watchdog,\n"
    "4 repeated I2C failures (the dsPIC stopped answering).\n"
    "See docs/khepera4.md for the robot-file keys.\n";

#if COOP_KHEPERA_FAKE
const char* kLibkhepera = "libkhepera TEST DOUBLE (tests/khepera/fake_libkhepera): not for a robot";
#else
const char* kLibkhepera = "libkhepera 2.1 (K-Team)";
#endif

// The robot's clock: monotonic seconds since the program started.
class MonotonicClock {
 public:
  double operator()() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

class Log {
 public:
  explicit Log(const std::string& path) : out_(path, std::ios::app) {
    if (!out_) throw std::runtime_error(path + ": cannot open the log file");
    out_ << std::fixed << std::setprecision(3);
  }
  template <typename T>
  Log& operator<<(const T& v) {
    out_ << v;
    return *this;
  }
  // Thread-safe: the backend reports from its watchdog thread too.
  void line(double t, const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    out_ << t << " " << text << "\n";
    out_.flush();  // the robot may lose power at any moment
  }

 private:
  std::mutex mutex_;
  std::ofstream out_;
};

std::string describe(const coop::net::LinkStats& s) {
  std::ostringstream o;
  o << "recv " << s.received << " ok " << s.accepted << " malformed " << s.malformed << " badkey "
    << s.unauthenticated << " replayed " << s.replayed << " ignored " << s.ignored << " lost "
    << s.lost;
  return o.str();
}

void report_wrong_version(const char* link, const coop::net::LinkStats& s, std::uint64_t& reported,
                          double now_s, Log& log) {
  if (s.wrong_version == reported) return;
  reported = s.wrong_version;
  log.line(now_s, link + s.wrong_version_message);
}

// Logs when the camera's newest frame gets older than a stalled read allows, and when it
// recovers (kb_frameRead takes three frame periods: see KheperaRobot::camera_stall_age_s).
bool report_camera(coop::khepera::KheperaRobot& robot, double now_s, bool was_stalled, Log& log) {
  const double age_s = robot.camera_frame_age_s(now_s);
  const bool stalled = age_s > robot.camera_stall_age_s();
  if (stalled != was_stalled) {
    std::ostringstream o;
    o << (stalled ? "camera stalled: newest frame " : "camera recovered: newest frame ") << age_s
      << " s old (" << robot.camera_read_failures() << " failed reads)";
    log.line(now_s, o.str());
  }
  return stalled;
}

int run(const coop::RobotFile& rf) {
  using namespace coop;
  const net::Key key = net::load_key_file(rf.key_file);
  MonotonicClock mono;
  const net::Clock clock = mono;
  Log log(rf.log_file);
  log.line(clock(), "start robot " + std::to_string(rf.robot_id) + " with " + kLibkhepera);

  std::vector<net::Endpoint> peers;
  for (const std::string& p : rf.peers) peers.push_back(net::parse_endpoint(p));
  net::NetObserverFeed feed(net::parse_endpoint(rf.observer_listen), key, clock);
  if (!rf.observer_host.empty()) {
    feed.accept_only_from(net::parse_endpoint(rf.observer_host + ":0").address);
  }
  net::NetPeerLink link(net::parse_endpoint(rf.peer_listen), peers, key, rf.robot_id, clock);
  feed.set_faults(rf.link, rf.seed ^ 0x4F42u);  // distinct streams for the two readers
  link.set_faults(rf.link, rf.seed ^ 0x5045u);

  khepera::KheperaConfig config;
  config.use_camera = rf.camera;
  config.watchdog_timeout_s = rf.watchdog_s;
  khepera::KheperaRobot robot(config, clock,
                              [&log, &clock](const std::string& l) { log.line(clock(), l); });
  robot.led().set(rf.marker);
  khepera::BatteryStatus battery;
  if (robot.read_battery(&battery)) {
    std::ostringstream b;
    b << "battery " << battery.voltage_v << " V " << battery.remaining_percent << " %";
    log.line(clock(), b.str());
  }

  Controller controller(rf.behavior, rf.robot_id, rf.seed, rf.initial_state);
  Robot view = robot.view(rf.robot_id, &feed, &link);
  const double period_s = 1.0 / rf.tick_hz;
  std::size_t logged = 0;
  double next_report_s = 0.0;
  std::uint64_t wrong_versions[2] = {0, 0};  // peers, Observer: counts already reported
  robot.control_tick(clock());
  robot.start_watchdog_thread();
  const auto t0 = std::chrono::steady_clock::now();
  long tick = 0;
  const char* reason = "signal";
  bool camera_stalled = false;
  for (;; ++tick) {
    if (khepera::stop_requested()) break;
    const double now_s = clock();
    if (rf.duration_s > 0.0 && now_s >= rf.duration_s) {
      reason = "duration reached";
      break;
    }
    if (robot.watchdog_tripped()) {
      std::ostringstream w;
      w << "WATCHDOG: no control tick for " << rf.watchdog_s << " s; robot stopped";
      log.line(now_s, w.str());
      return 3;
    }
    if (robot.i2c_tripped()) {
      log.line(now_s, "I2C: the dsPIC stopped answering; robot stopped");
      return 4;
    }
    if (rf.camera) camera_stalled = report_camera(robot, now_s, camera_stalled, log);
    robot.control_tick(now_s);
    controller.tick(now_s, view);
    const auto& tr = controller.transitions();
    for (; logged < tr.size(); ++logged) {
      log.line(tr[logged].time_s, std::string(to_string(tr[logged].from)) + " -> " +
                                      to_string(tr[logged].to) + " (" + tr[logged].stimulus + ")");
    }
    if (now_s >= next_report_s) {
      // An out-of-date peer or Observer: its datagrams are dropped; said once per report.
      report_wrong_version("peers: ", link.stats(), wrong_versions[0], now_s, log);
      report_wrong_version("observer: ", feed.stats(), wrong_versions[1], now_s, log);
      std::ostringstream r;
      r << "state " << to_string(controller.state()) << " status " << to_string(controller.status())
        << " observer age " << net::observer_age_s(feed.latest(), now_s) << " s ["
        << describe(feed.stats()) << "] peers [" << describe(link.stats()) << "] i2c failures "
        << robot.i2c_failures() << " ir failures " << robot.ir_failures();
      log.line(now_s, r.str());
      next_report_s = now_s + 1.0;
    }
    // Fixed-rate schedule: sleep to the next tick boundary, never accumulate drift.
    std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                           std::chrono::duration<double>((tick + 1) * period_s)));
  }
  robot.safe_stop();
  log.line(clock(),
           std::string("safe stop (") + reason + ") after " + std::to_string(tick) + " ticks");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  bool check_only = false;
  std::string path;
  coop::tool::Args words(argc, argv);
  while (!words.done()) {
    const std::string a = words.next();
    if (a == "--help" || a == "-h") {
      std::cout << kUsage << "Built with " << kLibkhepera << ".\n";
      return 0;
    } else if (a == "--version") {
      std::cout << coop::tool::version_line("coop-robot") << " (" << kLibkhepera << ")\n";
      return 0;
    } else if (a == "--check") {
      check_only = true;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "coop-robot: unknown option " << a << "\n" << kUsage;
      return 2;
    } else if (path.empty()) {
      path = a;
    } else {
      std::cerr << "coop-robot: one robot file only\n" << kUsage;
      return 2;
    }
  }
  if (path.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  coop::khepera::install_stop_handlers();
  coop::RobotFile rf;
  try {
    rf = coop::load_robot_file(path);
    coop::net::load_key_file(rf.key_file);
    for (const std::string& p : rf.peers) coop::net::parse_endpoint(p);
  } catch (const std::exception& e) {
    std::cerr << "coop-robot: " << e.what() << "\n";
    return 2;
  }
  if (check_only) {
    std::cout << path << ": ok (robot " << rf.robot_id << ", " << rf.peers.size() << " peers)\n";
    return 0;
  }
  try {
    return run(rf);  // the robot's destructor stops it safely on every way out
  } catch (const std::exception& e) {
    std::cerr << "coop-robot: " << e.what() << "\n";
    return 1;
  }
}
