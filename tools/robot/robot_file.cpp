#include "robot_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace coop {
namespace {

std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return std::string();
  const std::size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Strips a comment: '#' at the start or after whitespace (YAML's rule).
std::string strip_comment(const std::string& s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t')) return s.substr(0, i);
  }
  return s;
}

bool known_top_key(const std::string& key) {
  static const char* const kKeys[] = {
      "robot_id",       "key_file",     "observer_listen", "observer_host",      "peer_listen",
      "peers",          "log_file",     "tick_hz",         "duration_s",         "seed",
      "initial_state",  "marker_rgb",   "camera",          "watchdog_s",         "link_loss",
      "link_duplicate", "link_reorder", "link_delay_s",    "link_reorder_hold_s"};
  for (const char* k : kKeys) {
    if (key == k) return true;
  }
  return false;
}

std::string unquote(const std::string& v) {
  if (v.size() >= 2 &&
      ((v.front() == '"' && v.back() == '"') || (v.front() == '\'' && v.back() == '\''))) {
    return v.substr(1, v.size() - 2);
  }
  return v;
}

class Parser {
 public:
  Parser(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw RobotFileError(file_, line_, key, msg);
  }

  double number(const std::string& key, const std::string& v) const {
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(d)) {
      fail(key, "'" + v + "' is not a number");
    }
    return d;
  }

  long integer(const std::string& key, const std::string& v, long lo, long hi) const {
    const double d = number(key, v);
    if (d != std::floor(d) || d < lo || d > hi) {
      fail(key, "'" + v + "' must be a whole number in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
    }
    return static_cast<long>(d);
  }

  bool boolean(const std::string& key, const std::string& v) const {
    if (v == "true" || v == "on" || v == "yes") return true;
    if (v == "false" || v == "off" || v == "no") return false;
    fail(key, "'" + v + "' is not true/false");
  }

  void top(RobotFile& rf, const std::string& key, const std::string& v) {
    if (key == "robot_id") {
      rf.robot_id = static_cast<int>(integer(key, v, 0, 65535));
    } else if (key == "key_file") {
      rf.key_file = v;
    } else if (key == "observer_listen") {
      rf.observer_listen = v;
    } else if (key == "observer_host") {
      rf.observer_host = v;
    } else if (key == "peer_listen") {
      rf.peer_listen = v;
    } else if (key == "peers") {
      rf.peers.clear();
      std::stringstream list(v);
      std::string item;
      while (std::getline(list, item, ',')) {
        item = trim(item);
        if (item.empty()) fail(key, "empty entry in the peer list");
        if (item.find(':') == std::string::npos) fail(key, "'" + item + "' is not host:port");
        rf.peers.push_back(item);
      }
    } else if (key == "log_file") {
      rf.log_file = v;
    } else if (key == "tick_hz") {
      rf.tick_hz = number(key, v);
      if (rf.tick_hz < 1.0 || rf.tick_hz > 200.0) fail(key, "must be within [1, 200] Hz");
    } else if (key == "duration_s") {
      rf.duration_s = number(key, v);
      if (rf.duration_s < 0.0) fail(key, "must not be negative");
    } else if (key == "seed") {
      rf.seed = static_cast<std::uint64_t>(integer(key, v, 0, 2147483647L));
    } else if (key == "initial_state") {
      if (!behavior_state_from_name(v, &rf.initial_state)) {
        fail(key, "'" + v + "' is not a state (search, approach, reposition, ready_to_push)");
      }
    } else if (key == "marker_rgb") {
      std::stringstream list(v);
      std::string item;
      int channel[3], n = 0;
      while (std::getline(list, item, ',')) {
        if (n == 3) fail(key, "needs exactly three values r, g, b");
        channel[n++] = static_cast<int>(integer(key, trim(item), 0, 255));
      }
      if (n != 3) fail(key, "needs exactly three values r, g, b");
      rf.marker.r = static_cast<std::uint8_t>(channel[0]);
      rf.marker.g = static_cast<std::uint8_t>(channel[1]);
      rf.marker.b = static_cast<std::uint8_t>(channel[2]);
    } else if (key == "camera") {
      rf.camera = boolean(key, v);
    } else if (key == "watchdog_s") {
      rf.watchdog_s = number(key, v);
      if (rf.watchdog_s < 0.05 || rf.watchdog_s > 5.0) fail(key, "must be within [0.05, 5] s");
    } else if (key.rfind("link_", 0) == 0) {
      link_fault(rf.link, key, number(key, v));
    } else {
      fail(key, "unknown key");
    }
  }

  // The scenario's link.* keys (the same ranges as docs/scenarios.md), on what this robot receives.
  void link_fault(LinkFaults& f, const std::string& key, double v) const {
    const bool hold = key == "link_delay_s" || key == "link_reorder_hold_s";
    const double hi = key == "link_loss" ? 0.95 : hold ? 10.0 : 1.0;
    if (v < 0.0 || v > hi) {
      fail(key, "must be within [0, " +
                    std::string(key == "link_loss" ? "0.95"
                                : hold             ? "10"
                                                   : "1") +
                    "]" + (hold ? " s" : ""));
    }
    if (key == "link_loss") f.loss = v;
    if (key == "link_duplicate") f.duplicate = v;
    if (key == "link_reorder") f.reorder = v;
    if (key == "link_delay_s") f.delay_s = v;
    if (key == "link_reorder_hold_s") f.reorder_hold_s = v;
  }

  RobotFile parse(const std::string& text) {
    RobotFile rf;
    std::set<std::string> seen;
    bool in_behavior = false;
    std::istringstream in(text);
    std::string raw;
    line_ = 0;
    while (std::getline(in, raw)) {
      ++line_;
      if (raw.find('\t') != std::string::npos) fail("", "tabs are not allowed (YAML)");
      const std::string content = strip_comment(raw);
      if (trim(content).empty()) continue;
      const bool indented = content[0] == ' ';
      const std::size_t colon = content.find(':');
      if (colon == std::string::npos) fail(trim(content), "expected 'key: value'");
      const std::string key = trim(content.substr(0, colon));
      const std::string value = unquote(trim(content.substr(colon + 1)));
      if (indented) {
        if (!in_behavior) fail(key, "indented line outside the behavior: block");
        const std::string path = "behavior." + key;
        if (!seen.insert(path).second) fail(path, "given twice");
        if (value.empty()) fail(path, "missing value");
        const std::string why = set_behavior_param(rf.behavior, key, number(path, value));
        if (!why.empty()) fail(path, why);
        continue;
      }
      in_behavior = false;
      if (!seen.insert(key).second) fail(key, "given twice");
      if (key == "behavior") {
        if (!value.empty()) fail(key, "the behavior block takes indented key: value lines");
        in_behavior = true;
        continue;
      }
      if (!known_top_key(key)) {
        fail(key,
             key == "behaviour" ? "unknown key (the block is spelled 'behavior')" : "unknown key");
      }
      if (value.empty()) fail(key, "missing value");
      top(rf, key, value);
    }
    line_ = 0;
    if (rf.robot_id < 0) fail("robot_id", "required");
    if (rf.key_file.empty()) fail("key_file", "required");
    const std::string why = check_behavior_params(rf.behavior);
    if (!why.empty()) fail("behavior", why);
    if (rf.log_file.empty()) rf.log_file = "coop-robot-" + std::to_string(rf.robot_id) + ".log";
    return rf;
  }

 private:
  std::string file_;
  int line_ = 0;
};

std::string dir_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

}  // namespace

RobotFileError::RobotFileError(const std::string& f, int l, const std::string& k,
                               const std::string& message)
    : std::runtime_error(f + (l > 0 ? ":" + std::to_string(l) : std::string()) +
                         (k.empty() ? std::string() : ": " + k) + ": " + message),
      file(f),
      line(l),
      key(k) {}

bool behavior_state_from_name(const std::string& name, BehaviorState* out) {
  static const struct {
    const char* name;
    BehaviorState state;
  } kNames[] = {{"search", BehaviorState::kSearch},
                {"approach", BehaviorState::kApproach},
                {"reposition", BehaviorState::kReposition},
                {"ready_to_push", BehaviorState::kReadyToPush}};
  for (const auto& n : kNames) {
    if (name == n.name) {
      *out = n.state;
      return true;
    }
  }
  return false;
}

RobotFile parse_robot_file(const std::string& text, const std::string& file) {
  return Parser(file).parse(text);
}

RobotFile load_robot_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RobotFileError(path, 0, "", "cannot read the robot file");
  std::ostringstream text;
  text << in.rdbuf();
  RobotFile rf = parse_robot_file(text.str(), path);
  if (rf.key_file[0] != '/') rf.key_file = dir_of(path) + rf.key_file;
  return rf;
}

}  // namespace coop
