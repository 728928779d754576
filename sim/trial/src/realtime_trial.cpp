#include "coop/trial/realtime_trial.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "coop/net/link.hpp"
#include "coop/observer/detector.hpp"
#include "coop/robot_link/processes.hpp"
#include "coop/sim/render/scene_renderer.hpp"
#include "coop/trial/rng.hpp"
#include "coop/trial/stop.hpp"
#include "coop/trial/trial_metrics.hpp"
#include "loop_parts.hpp"

namespace coop::trial {
namespace {

namespace fs = std::filesystem;
using SteadyClock = std::chrono::steady_clock;

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string hex_of(const net::Key& key) {
  std::string out;
  char b[3];
  for (std::uint8_t v : key.bytes) {
    std::snprintf(b, sizeof b, "%02x", v);
    out += b;
  }
  return out;
}

// Distinct free UDP ports on 127.0.0.1: bound together (so they differ), then released for
// the robots. Another program could take one in between; on loopback in a test run that is rare,
// and the robot then fails to start with a clear bind error.
std::vector<std::uint16_t> free_udp_ports(int count) {
  std::vector<net::UdpSocket> held;
  std::vector<std::uint16_t> ports;
  for (int i = 0; i < count; ++i) {
    held.emplace_back(net::loopback(0));
    ports.push_back(held.back().local_endpoint().port);
  }
  return ports;
}

// The behaviour parameters as robot-file lines, with every key the scenario's table knows.
std::string behavior_block(const BehaviorParams& p) {
  std::size_t n = 0;
  const BehaviorParamInfo* table = behavior_param_table(&n);
  std::ostringstream o;
  o.precision(15);  // round-trips the parameters as written (0.1, not 0.10000000000000001)
  o << "behavior:\n";
  for (std::size_t i = 0; i < n; ++i) {
    o << "  " << table[i].key << ": ";
    if (table[i].is_integer)
      o << p.*(table[i].int_field) << "\n";
    else
      o << p.*(table[i].real_field) << "\n";
  }
  return o.str();
}

// The scenario's link.* faults as robot-file keys: each robot injects them on what it receives,
// as the in-process trial does.
std::string link_block(const LinkFaults& f) {
  if (!f.active()) return "";
  std::ostringstream o;
  o.precision(15);
  o << "link_loss: " << f.loss << "\nlink_duplicate: " << f.duplicate
    << "\nlink_reorder: " << f.reorder << "\nlink_delay_s: " << f.delay_s
    << "\nlink_reorder_hold_s: " << f.reorder_hold_s << "\n";
  return o.str();
}

struct RobotEndpoints {
  std::uint16_t observer_port, peer_port;
};

std::string robot_file_text(const sim::Scenario& sc, std::size_t i,
                            const std::vector<RobotEndpoints>& ports, std::uint64_t seed,
                            bool docked, const fs::path& log_dir, double watchdog_s) {
  const sim::RobotConfig& rc = sc.robots[i];
  std::ostringstream o;
  o << "# written by coop run --robots-external for robot " << rc.id << "\n"
    << "robot_id: " << rc.id << "\nkey_file: lab.key\n"
    << "observer_listen: 127.0.0.1:" << ports[i].observer_port << "\n"
    << "observer_host: 127.0.0.1\n"
    << "peer_listen: 127.0.0.1:" << ports[i].peer_port << "\npeers: ";
  const char* sep = "";
  for (std::size_t j = 0; j < sc.robots.size(); ++j) {
    if (j == i) continue;
    o << sep << "127.0.0.1:" << ports[j].peer_port;
    sep = ", ";
  }
  // coop-robot opens its log relative to its working folder (the robot's home): give it whole.
  o << "\nlog_file: " << (log_dir / ("robot" + std::to_string(rc.id) + ".log")).string() << "\n"
    << "tick_hz: " << sc.timing.control_hz << "\nduration_s: 0\nseed: " << seed << "\n"
    << "initial_state: " << (docked ? "reposition" : "search") << "\n"
    << "marker_rgb: " << int(rc.top_led.r) << ", " << int(rc.top_led.g) << ", " << int(rc.top_led.b)
    << "\ncamera: on\nwatchdog_s: " << watchdog_s << "\n"
    << link_block(sc.link) << behavior_block(sc.behavior);
  return o.str();
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error(path.string() + ": cannot write");
}

// Time share and transition counts from the robots' logged transitions, pooled.
void behaviour_stats(TrialRecord& rec, const std::vector<std::vector<Transition>>& per_robot,
                     double end_s) {
  double total = 0.0;
  for (const std::vector<Transition>& tr : per_robot) {
    for (std::size_t k = 0; k < tr.size(); ++k) {
      const double from = std::max(0.0, tr[k].time_s);
      const double to = k + 1 < tr.size() ? std::max(0.0, tr[k + 1].time_s) : end_s;
      const double d = std::max(0.0, std::min(to, end_s) - from);
      rec.time_share[static_cast<std::size_t>(tr[k].to)] += d;
      total += d;
      if (tr[k].stimulus == "start") continue;
      rec.transitions_into[static_cast<std::size_t>(tr[k].to)]++;
      rec.transitions_total++;
    }
  }
  if (total > 0)
    for (double& s : rec.time_share) s /= total;
}

bool state_from_label(const std::string& label, BehaviorState* out) {
  for (int s = 0; s < kBehaviorStateCount; ++s)
    if (label == to_string(static_cast<BehaviorState>(s))) {
      *out = static_cast<BehaviorState>(s);
      return true;
    }
  return false;
}

// The last "state ... [observer counters] peers [peer counters]" line of a robot log.
void parse_status_counters(const std::string& log, RobotProcessReport& r) {
  const std::size_t at = log.rfind(" observer age ");
  if (at == std::string::npos) return;
  const std::size_t a0 = log.find('[', at), a1 = log.find(']', a0);
  if (a0 == std::string::npos || a1 == std::string::npos) return;
  const std::size_t b0 = log.find('[', a1), b1 = log.find(']', b0);
  if (b0 == std::string::npos || b1 == std::string::npos) return;
  r.observer = parse_link_counters(log.substr(a0 + 1, a1 - a0 - 1));
  r.peers = parse_link_counters(log.substr(b0 + 1, b1 - b0 - 1));
}

class RealtimeTrial {
 public:
  RealtimeTrial(const sim::Scenario& scenario, const RealtimeOptions& opt,
                SharedRenderContext& context)
      : scenario_(scenario),
        opt_(opt),
        placed_(place_trial(scenario, opt.trial.trial, opt.trial.base_seed)),
        seed_(placed_.seed),
        placement_(placed_.placement),
        sc_(placed_.scenario),
        world_(sc_, derive_seed(seed_, kWorld)),
        renderer_(context.get(), sc_, derive_seed(seed_, kRender)),
        detector_(sc_.observer) {
    detector_.set_marker_sizes(marker_size_map(sc_, renderer_.overhead_model()));
    if (opt.robot_command.empty()) throw std::invalid_argument("no robot program given");
    if (!(opt.pace > 0.0)) throw std::invalid_argument("pace must be positive");
  }

  RealtimeOutput run() {
    const auto wall_start = SteadyClock::now();
    warm_up();
    setup_files();
    robot_link::RobotLinkServer server(
        (fs::path(opt_.work_dir) / "sim.sock").string(), world_,
        [this](int i, ImageRgb& img) { renderer_.render_eye(world_.snapshot(), i, img); },
        opt_.faults.library);
    // After the server, so robots are stopped (and reaped) before it closes their sockets.
    robot_link::ProcessGroup robots;
    const net::Clock wall = [t = SteadyClock::now()] {
      return std::chrono::duration<double>(SteadyClock::now() - t).count();
    };
    net::ObserverPublisher publisher(observer_destinations(), key_, wall);
    spawn(robots, server.socket_path());
    wait_for_robots(robots, server);
    out_.realtime.startup_s = seconds_since(spawn_wall_);
    loop(robots, server, publisher, wall);
    finish_trial(server.world_mutex());
    shut_down(robots, server);
    report_robots(server);
    out_.trial.record.wall_time_s = seconds_since(wall_start);
    return std::move(out_);
  }

 private:
  // The first frames compile shaders (tens to hundreds of ms): done before any robot waits on
  // this process, else its first I2C call would block past the robot's 200 ms watchdog.
  void warm_up() {
    const sim::WorldSnapshot snap = world_.snapshot();
    renderer_.render_overhead(snap, frame_);
    detector_.detect(frame_, 0, 0.0);
    ImageRgb eye;
    for (int i = 0; i < world_.robot_count(); ++i) renderer_.render_eye(snap, i, eye);
  }

  void setup_files() {
    fs::create_directories(opt_.work_dir);
    const fs::path dir = fs::absolute(opt_.work_dir);
    key_ = net::random_key();
    write_file(fs::path(opt_.work_dir) / "lab.key", hex_of(key_) + "\n");
    const std::vector<std::uint16_t> p = free_udp_ports(2 * static_cast<int>(sc_.robots.size()));
    for (std::size_t i = 0; i < sc_.robots.size(); ++i)
      ports_.push_back(RobotEndpoints{p[2 * i], p[2 * i + 1]});
    for (std::size_t i = 0; i < sc_.robots.size(); ++i) {
      const std::string name = "robot" + std::to_string(sc_.robots[i].id);
      const fs::path file = fs::path(opt_.work_dir) / (name + ".robot");
      // coop-robot appends to its log; this trial's log must hold this trial only.
      fs::remove(dir / (name + ".log"));
      fs::remove(dir / (name + ".out"));
      // Robot files take seeds below 2^31: the controller seed is folded into that range.
      const std::uint64_t seed = derive_seed(seed_, kController + i) & 0x7FFFFFFFu;
      write_file(file, robot_file_text(sc_, i, ports_, seed, placement_.docked, dir,
                                       opt_.robot_watchdog_s));
      robot_files_.push_back(file.string());
    }
  }

  std::vector<net::Endpoint> observer_destinations() const {
    std::vector<net::Endpoint> to;
    for (const RobotEndpoints& e : ports_) to.push_back(net::loopback(e.observer_port));
    return to;
  }

  void spawn(robot_link::ProcessGroup& robots, const std::string& socket) {
    spawn_wall_ = SteadyClock::now();
    for (std::size_t i = 0; i < robot_files_.size(); ++i) {
      robot_link::ProcessSpec spec;
      spec.argv = opt_.robot_command;
      spec.argv.push_back(robot_files_[i]);
      spec.env = {{"COOP_SIM_SOCKET", socket}, {"COOP_SIM_ROBOT", std::to_string(i)}};
      spec.output_file =
          (fs::path(opt_.work_dir) / ("robot" + std::to_string(sc_.robots[i].id) + ".out"))
              .string();
      robots.spawn(spec);
    }
    for (const std::string& w : opt_.robot_command)
      out_.realtime.robot_command += (out_.realtime.robot_command.empty() ? "" : " ") + w;
  }

  void wait_for_robots(robot_link::ProcessGroup& robots, robot_link::RobotLinkServer& server) {
    const auto until = spawn_wall_ + std::chrono::duration<double>(opt_.startup_timeout_s);
    for (;;) {
      bool all = true;
      for (int i = 0; i < robots.size(); ++i) all = all && server.connected(i, true);
      if (all) return;
      robots.reap();
      for (int i = 0; i < robots.size(); ++i)
        if (robots.exited(i))
          throw std::runtime_error("robot " + std::to_string(sc_.robots[i].id) +
                                   " exited with code " + std::to_string(robots.exit_code(i)) +
                                   " before connecting (see " + opt_.work_dir + ")");
      if (SteadyClock::now() > until)
        throw std::runtime_error("the robots did not connect within " +
                                 std::to_string(opt_.startup_timeout_s) + " s");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  SteadyClock::time_point wall_of_step(std::uint64_t step) const {
    const double s = static_cast<double>(step) * world_.step_s() / opt_.pace + slipped_s_;
    return t0_ +
           std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
  }

  bool observer_silent(double now) const {
    const RealtimeFaults& f = opt_.faults;
    if (sc_.experiment.observer_outage.covers(now)) return true;
    return f.observer_stop_start_s >= 0.0 && now >= f.observer_stop_start_s &&
           now < f.observer_stop_start_s + f.observer_stop_duration_s;
  }

  void observer_frame(std::mutex& world_mutex, net::ObserverPublisher& publisher,
                      const net::Clock& wall) {
    sim::WorldSnapshot snap;
    std::uint64_t state_hash = 0;
    {
      std::lock_guard<std::mutex> lock(world_mutex);
      snap = world_.snapshot();
      state_hash = world_.state_hash();
    }
    const double captured = wall();
    renderer_.render_overhead(snap, frame_);
    last_ = detector_.detect(frame_, ++seq_, snap.time_s);
    have_frame_ = true;
    ObserverPoints pts = last_.points();
    log_.add(sc_, snap, pts, state_hash);
    pts.stamp_s = captured;  // on the publisher's (wall) clock
    if (!observer_silent(snap.time_s)) publisher.publish(pts);
  }

  // One physics step with what falls due on it; true when the trial is over.
  bool step(robot_link::RobotLinkServer& server, net::ObserverPublisher& publisher,
            const net::Clock& wall) {
    if (frames_.due(steps_))
      observer_frame(server.world_mutex(), publisher, wall);
    else if (!observer_silent(world_.time_s()))
      publisher.repeat_if_due(1.0 / sc_.timing.control_hz);  // as the in-process link repeats
    sim::WorldSnapshot snap;
    {
      std::lock_guard<std::mutex> lock(server.world_mutex());
      world_.step();
      snap = world_.snapshot();
    }
    ++steps_;
    server.release_due_frames();
    const ObserverPoints latest = have_frame_ ? last_.points() : ObserverPoints{};
    return trial_over(sc_, snap, have_frame_ ? &latest : nullptr, stop_);
  }

  // Paces the world to the wall clock and serves the robots in between steps.
  void loop(robot_link::ProcessGroup& robots, robot_link::RobotLinkServer& server,
            net::ObserverPublisher& publisher, const net::Clock& wall) {
    RealtimeReport& rt = out_.realtime;
    t0_ = SteadyClock::now();
    double lag_sum = 0.0;
    auto next_reap = t0_;
    for (;;) {
      auto now = SteadyClock::now();
      bool over = false;
      while (!over && now >= wall_of_step(steps_ + 1)) {
        const double lag = std::chrono::duration<double>(now - wall_of_step(steps_ + 1)).count();
        rt.worst_lag_s = std::max(rt.worst_lag_s, lag);
        lag_sum += lag;
        if (lag > opt_.max_lag_s) {  // not worth catching up: let simulated time slip
          slipped_s_ += lag;
          rt.slipped_s += lag;
          ++rt.slips;
        }
        over = step(server, publisher, wall);
        now = SteadyClock::now();
      }
      if (over) break;
      if (opt_.interrupt && opt_.interrupt->load()) {
        rt.interrupted = true;
        stop_.reason = "interrupted";
        break;
      }
      if (now >= next_reap) {
        next_reap = now + std::chrono::milliseconds(100);
        if (robot_died(robots)) break;
      }
      // The server thread answers the robots meanwhile.
      std::this_thread::sleep_until(wall_of_step(steps_ + 1));
    }
    rt.wall_s = seconds_since(t0_);
    rt.sim_s = static_cast<double>(steps_) * world_.step_s();
    rt.pace = rt.sim_s / std::max(1e-9, rt.wall_s);
    rt.mean_lag_s = steps_ ? lag_sum / static_cast<double>(steps_) : 0.0;
  }

  bool robot_died(robot_link::ProcessGroup& robots) {
    robots.reap();
    for (int i = 0; i < robots.size(); ++i)
      if (robots.exited(i)) {
        died_ = true;
        stop_.reason = "robot " + std::to_string(sc_.robots[i].id) + " exited with code " +
                       std::to_string(robots.exit_code(i)) + " during the trial";
        return true;
      }
    return false;
  }

  void finish_trial(std::mutex& world_mutex) {
    TrialOutput& out = out_.trial;
    TrialRecord& rec = out.record;
    sim::WorldSnapshot end;
    std::uint64_t state_hash = 0;
    {
      std::lock_guard<std::mutex> lock(world_mutex);  // the robots are still running
      end = world_.snapshot();
      state_hash = world_.state_hash();
    }
    renderer_.render_overhead(end, frame_);
    last_ = detector_.detect(frame_, ++seq_, end.time_s);
    log_.add(sc_, end, last_.points(), state_hash);
    end_s_ = end.time_s;
    fill_record_start(rec, scenario_, sc_, opt_.trial.trial, seed_, placement_);
    rec.outcome = stop_.stop
                      ? Outcome::kSuccess
                      : (died_ || out_.realtime.interrupted ? Outcome::kError : Outcome::kTimeout);
    fill_record_end(rec, sc_, renderer_.overhead_model(), log_.trace, end, placement_.box, stop_,
                    log_.tally);
    out.physics_steps = steps_;
    out.trajectory_hash = log_.hash;
    out.trace = std::move(log_.trace);
  }

  void shut_down(robot_link::ProcessGroup& robots, robot_link::RobotLinkServer& server) {
    // The robots' safe stop still talks to the dsPIC and joins the camera thread: the server
    // thread keeps answering until they have exited.
    server.set_draining();
    server.release_due_frames();
    const auto t = SteadyClock::now();
    robots.terminate_all(opt_.shutdown_grace_s);
    out_.realtime.shutdown_s = seconds_since(t);
    for (int i = 0; i < robots.size(); ++i) exit_codes_.push_back(robots.exit_code(i));
  }

  void report_robots(const robot_link::RobotLinkServer& server) {
    // A robot's clock starts when its program does, about when it was spawned.
    const double offset_s = -std::chrono::duration<double>(t0_ - spawn_wall_).count();
    std::vector<std::vector<Transition>> per_robot;
    for (std::size_t i = 0; i < sc_.robots.size(); ++i) {
      RobotProcessReport r;
      r.robot_id = sc_.robots[i].id;
      r.exit_code = exit_codes_[i];
      r.log_file =
          (fs::path(opt_.work_dir) / ("robot" + std::to_string(r.robot_id) + ".log")).string();
      const std::string log = read_text(r.log_file);
      const std::size_t at = log.rfind(" safe stop (");
      if (at != std::string::npos) {
        r.safe_stop = true;
        r.stop_line = log.substr(at + 1, log.find('\n', at) - at - 1);
      }
      parse_status_counters(log, r);
      r.library = server.counters(static_cast<int>(i));
      per_robot.push_back(parse_robot_log_transitions(log, offset_s));
      for (const Transition& t : per_robot.back())
        out_.trial.transitions.push_back(RobotTransition{r.robot_id, t});
      out_.realtime.robots.push_back(r);
      out_.trial.eye_frames += static_cast<int>(r.library.frames);
      out_.trial.eye_frames_drawn += static_cast<int>(r.library.frames);  // served on request
    }
    behaviour_stats(out_.trial.record, per_robot, end_s_);
  }

  const sim::Scenario& scenario_;
  const RealtimeOptions& opt_;
  PlacedTrial placed_;
  std::uint64_t seed_;
  const Placement& placement_;
  const sim::Scenario& sc_;
  sim::World world_;
  sim::render::SceneRenderer renderer_;
  observer::Detector detector_;
  StepSchedule frames_{sc_.timing.physics_hz, sc_.experiment.observer.rate_hz};

  net::Key key_;
  std::vector<RobotEndpoints> ports_;
  std::vector<std::string> robot_files_;
  std::vector<int> exit_codes_;
  SteadyClock::time_point spawn_wall_, t0_;
  double slipped_s_ = 0.0;
  std::uint64_t steps_ = 0;
  double end_s_ = 0.0;

  cv::Mat frame_;
  observer::Detections last_;
  bool have_frame_ = false;
  FrameLog log_;
  std::uint32_t seq_ = 0;
  StopCheck stop_;
  bool died_ = false;
  RealtimeOutput out_;
};

}  // namespace

bool RealtimeReport::clean_shutdown() const {
  if (robots.empty()) return false;
  for (const RobotProcessReport& r : robots)
    if (r.exit_code != 0 || !r.safe_stop) return false;
  return true;
}

RealtimeOutput run_realtime_trial(const sim::Scenario& scenario, const RealtimeOptions& options,
                                  SharedRenderContext& context) {
  RealtimeTrial t(scenario, options, context);
  return t.run();
}

std::vector<Transition> parse_robot_log_transitions(const std::string& text, double offset_s) {
  std::vector<Transition> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t sp = line.find(' '), arrow = line.find(" -> ");
    if (sp == std::string::npos || arrow == std::string::npos || arrow < sp) continue;
    const std::size_t paren = line.find(" (", arrow + 4);
    if (paren == std::string::npos || line.back() != ')') continue;
    Transition t{0.0, BehaviorState::kSearch, BehaviorState::kSearch, ""};
    char* end = nullptr;
    t.time_s = std::strtod(line.c_str(), &end) + offset_s;
    if (end != line.c_str() + sp) continue;
    if (!state_from_label(line.substr(sp + 1, arrow - sp - 1), &t.from) ||
        !state_from_label(line.substr(arrow + 4, paren - arrow - 4), &t.to))
      continue;
    t.stimulus = line.substr(paren + 2, line.size() - paren - 3);
    out.push_back(t);
  }
  return out;
}

LinkCounters parse_link_counters(const std::string& text) {
  LinkCounters c;
  std::istringstream in(text);
  std::string word;
  std::uint64_t value = 0;
  int seen = 0;
  while (in >> word >> value) {
    std::uint64_t* field = word == "recv"        ? &c.received
                           : word == "ok"        ? &c.accepted
                           : word == "malformed" ? &c.malformed
                           : word == "badkey"    ? &c.unauthenticated
                           : word == "replayed"  ? &c.replayed
                           : word == "ignored"   ? &c.ignored
                           : word == "lost"      ? &c.lost
                                                 : nullptr;
    if (field == nullptr) return LinkCounters{};
    *field = value;
    ++seen;
  }
  c.parsed = seen >= 6;  // "lost" (injected faults) came later
  return c;
}

namespace {

nlohmann::json link_json(const LinkCounters& c) {
  return {{"parsed", c.parsed},          {"received", c.received},
          {"accepted", c.accepted},      {"malformed", c.malformed},
          {"badkey", c.unauthenticated}, {"replayed", c.replayed},
          {"ignored", c.ignored},        {"lost", c.lost}};
}

}  // namespace

std::string realtime_report_json(const RealtimeReport& r) {
  nlohmann::json robots = nlohmann::json::array();
  for (const RobotProcessReport& b : r.robots)
    robots.push_back({{"robot_id", b.robot_id},
                      {"exit_code", b.exit_code},
                      {"safe_stop", b.safe_stop},
                      {"observer", link_json(b.observer)},
                      {"peers", link_json(b.peers)},
                      {"library",
                       {{"requests", b.library.requests},
                        {"frames", b.library.frames},
                        {"i2c_errors", b.library.i2c_errors},
                        {"bad_requests", b.library.bad_requests}}}});
  const nlohmann::json j = {{"robot_command", r.robot_command},
                            {"scheduling", r.scheduling},
                            {"startup_s", r.startup_s},
                            {"wall_s", r.wall_s},
                            {"sim_s", r.sim_s},
                            {"pace", r.pace},
                            {"worst_lag_s", r.worst_lag_s},
                            {"mean_lag_s", r.mean_lag_s},
                            {"slips", r.slips},
                            {"slipped_s", r.slipped_s},
                            {"shutdown_s", r.shutdown_s},
                            {"interrupted", r.interrupted},
                            {"clean_shutdown", r.clean_shutdown()},
                            {"robots", robots}};
  // Replace, not throw, on bytes that are not UTF-8 (a robot command is a user's path).
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace coop::trial
