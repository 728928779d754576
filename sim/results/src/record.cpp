#include "coop/trial/record.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace coop::trial {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string csv_num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string metrics_json(const MetricSet& m) {
  return "{\"completion_time_s\":" + num(m.completion_time_s) +
         ",\"path_efficiency\":" + num(m.path_efficiency) +
         ",\"angular_displacement_deg\":" + num(m.angular_displacement_deg) +
         ",\"cumulative_ad_deg\":" + num(m.cumulative_ad_deg) +
         ",\"final_distance_mm\":" + num(m.final_distance_mm) + "}";
}

std::string pose_json(const sim::Pose2& p) {
  return "{\"x\":" + num(p.x) + ",\"y\":" + num(p.y) + ",\"theta\":" + num(p.theta) + "}";
}

std::string vec_json(const sim::Vec2& v) {
  return "[" + num(v.x) + "," + num(v.y) + "]";
}

sim::Vec2 vec_from(const YAML::Node& n) {
  if (!n || !n.IsSequence() || n.size() != 2) return sim::Vec2{kNaN, kNaN};
  auto get = [](const YAML::Node& v) { return v.IsNull() ? kNaN : v.as<double>(); };
  return sim::Vec2{get(n[0]), get(n[1])};
}

// yaml-cpp reads JSON (a YAML subset); null → NaN.
double get_num(const YAML::Node& n, const char* key) {
  const YAML::Node v = n[key];
  if (!v || v.IsNull()) return kNaN;
  return v.as<double>();
}

MetricSet metrics_from(const YAML::Node& n) {
  MetricSet m;
  if (!n || !n.IsMap()) return m;
  m.completion_time_s = get_num(n, "completion_time_s");
  m.path_efficiency = get_num(n, "path_efficiency");
  m.angular_displacement_deg = get_num(n, "angular_displacement_deg");
  m.cumulative_ad_deg = get_num(n, "cumulative_ad_deg");
  m.final_distance_mm = get_num(n, "final_distance_mm");
  return m;
}

sim::Pose2 pose_from(const YAML::Node& n) {
  sim::Pose2 p;
  if (!n || !n.IsMap()) return p;
  p.x = get_num(n, "x");
  p.y = get_num(n, "y");
  p.theta = get_num(n, "theta");
  return p;
}

const char* state_name(int i) {
  return coop::to_string(static_cast<BehaviorState>(i));
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double parse_cell(const std::string& s) {
  return s.empty() ? kNaN : std::stod(s);
}

}  // namespace

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kTimeout:
      return "timeout";
    case Outcome::kError:
      return "error";
  }
  return "error";
}

Outcome outcome_from_string(const std::string& text) {
  if (text == "success") return Outcome::kSuccess;
  if (text == "timeout") return Outcome::kTimeout;
  return Outcome::kError;
}

namespace {

std::string link_json(const LinkCounts& c) {
  std::ostringstream o;
  o << "{\"sent\":" << c.sent << ",\"received\":" << c.received << ",\"dropped\":" << c.dropped
    << ",\"stale_stops\":" << c.stale_stops << '}';
  return o.str();
}

LinkCounts link_from(const YAML::Node& n) {
  LinkCounts c;
  if (!n) return c;
  c.sent = n["sent"].as<std::uint64_t>(0);
  c.received = n["received"].as<std::uint64_t>(0);
  c.dropped = n["dropped"].as<std::uint64_t>(0);
  c.stale_stops = n["stale_stops"].as<std::uint64_t>(0);
  return c;
}

}  // namespace

std::string record_to_json(const TrialRecord& r) {
  std::ostringstream o;
  o << "{\"scenario\":" << json_string(r.scenario)
    << ",\"scenario_file\":" << json_string(r.scenario_file) << ",\"trial\":" << r.trial
    << ",\"seed\":" << r.seed << ",\"outcome\":" << json_string(to_string(r.outcome))
    << ",\"stop_reason\":" << json_string(r.stop_reason) << ",\"sim_time_s\":" << num(r.sim_time_s)
    << ",\"wall_time_s\":" << num(r.wall_time_s) << ",\"observer\":" << metrics_json(r.observer)
    << ",\"truth\":" << metrics_json(r.truth) << ",\"time_share\":{";
  for (int i = 0; i < kBehaviorStateCount; ++i)
    o << (i ? "," : "") << json_string(state_name(i)) << ':'
      << num(r.time_share[static_cast<std::size_t>(i)]);
  o << "},\"transitions_into\":{";
  for (int i = 0; i < kBehaviorStateCount; ++i)
    o << (i ? "," : "") << json_string(state_name(i)) << ':'
      << r.transitions_into[static_cast<std::size_t>(i)];
  o << "},\"transitions_total\":" << r.transitions_total
    << ",\"observer_frames\":" << r.observer_frames
    << ",\"observer_valid_fraction\":" << num(r.observer_valid_fraction)
    << ",\"markers_valid_fraction\":" << num(r.markers_valid_fraction)
    << ",\"longest_markers_invalid_s\":" << num(r.longest_markers_invalid_s)
    << ",\"box_moved_m\":" << num(r.box_moved_m) << ",\"box_turned_deg\":" << num(r.box_turned_deg)
    << ",\"placement_attempts\":" << r.placement_attempts
    << ",\"start_box\":" << pose_json(r.start_box) << ",\"start_goal\":" << pose_json(r.start_goal)
    << ",\"arena_size\":" << vec_json(r.arena_size) << ",\"box_size\":" << vec_json(r.box_size)
    << ",\"goal_size\":" << vec_json(r.goal_size)
    << ",\"scenario_hash\":" << json_string(r.scenario_hash)
    << ",\"version\":" << json_string(r.version);
  if (r.links_counted) {
    o << ",\"observer_link\":" << link_json(r.observer_link)
      << ",\"peer_link\":" << link_json(r.peer_link);
  }
  o << '}';
  return o.str();
}

TrialRecord record_from_json(const std::string& line, const std::string& where) {
  TrialRecord r;
  try {
    const YAML::Node n = YAML::Load(line);
    if (!n.IsMap()) throw std::runtime_error("not a JSON object");
    r.scenario = n["scenario"].as<std::string>();
    r.scenario_file = n["scenario_file"].as<std::string>("");
    r.trial = n["trial"].as<int>();
    r.seed = n["seed"].as<std::uint64_t>();
    r.outcome = outcome_from_string(n["outcome"].as<std::string>());
    r.stop_reason = n["stop_reason"].as<std::string>("");
    r.sim_time_s = get_num(n, "sim_time_s");
    r.wall_time_s = get_num(n, "wall_time_s");
    r.observer = metrics_from(n["observer"]);
    r.truth = metrics_from(n["truth"]);
    for (int i = 0; i < kBehaviorStateCount; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (n["time_share"] && n["time_share"][state_name(i)])
        r.time_share[k] = get_num(n["time_share"], state_name(i));
      if (n["transitions_into"] && n["transitions_into"][state_name(i)])
        r.transitions_into[k] = n["transitions_into"][state_name(i)].as<int>();
    }
    r.transitions_total = n["transitions_total"].as<int>(0);
    r.observer_frames = n["observer_frames"].as<int>(0);
    r.observer_valid_fraction = get_num(n, "observer_valid_fraction");
    r.markers_valid_fraction = get_num(n, "markers_valid_fraction");
    r.longest_markers_invalid_s = get_num(n, "longest_markers_invalid_s");
    r.box_moved_m = get_num(n, "box_moved_m");
    r.box_turned_deg = get_num(n, "box_turned_deg");
    r.placement_attempts = n["placement_attempts"].as<int>(0);
    r.start_box = pose_from(n["start_box"]);
    r.start_goal = pose_from(n["start_goal"]);
    r.arena_size = vec_from(n["arena_size"]);
    r.box_size = vec_from(n["box_size"]);
    r.goal_size = vec_from(n["goal_size"]);
    r.scenario_hash = n["scenario_hash"].as<std::string>("");
    r.version = n["version"].as<std::string>("");
    r.links_counted = static_cast<bool>(n["observer_link"]);
    r.observer_link = link_from(n["observer_link"]);
    r.peer_link = link_from(n["peer_link"]);
  } catch (const std::exception& e) {
    throw std::runtime_error(where + ": bad trial record: " + e.what());
  }
  return r;
}

std::vector<TrialRecord> read_records_jsonl(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<TrialRecord> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    out.push_back(record_from_json(line, path + ":" + std::to_string(line_no)));
  }
  return out;
}

std::string records_csv_header() {
  std::string h = "scenario,trial,seed,outcome,stop_reason,sim_time_s,wall_time_s";
  for (const char* src : {"obs", "gt"})
    for (const char* m : {"completion_time_s", "path_efficiency", "angular_displacement_deg",
                          "cumulative_ad_deg", "final_distance_mm"})
      h += std::string(",") + src + "_" + m;
  for (int i = 0; i < kBehaviorStateCount; ++i) h += std::string(",share_") + state_name(i);
  for (int i = 0; i < kBehaviorStateCount; ++i) h += std::string(",into_") + state_name(i);
  return h +
         ",transitions_total,observer_frames,observer_valid_fraction,markers_valid_fraction,"
         "longest_markers_invalid_s,box_moved_m,box_turned_deg,placement_attempts,box_x,box_y,"
         "box_theta,goal_x,goal_y,scenario_hash,version";
}

std::string record_to_csv(const TrialRecord& r) {
  std::ostringstream o;
  o << csv_field(r.scenario) << ',' << r.trial << ',' << r.seed << ',' << to_string(r.outcome)
    << ',' << csv_field(r.stop_reason) << ',' << csv_num(r.sim_time_s) << ','
    << csv_num(r.wall_time_s);
  for (const MetricSet* m : {&r.observer, &r.truth})
    o << ',' << csv_num(m->completion_time_s) << ',' << csv_num(m->path_efficiency) << ','
      << csv_num(m->angular_displacement_deg) << ',' << csv_num(m->cumulative_ad_deg) << ','
      << csv_num(m->final_distance_mm);
  for (double s : r.time_share) o << ',' << csv_num(s);
  for (int c : r.transitions_into) o << ',' << c;
  o << ',' << r.transitions_total << ',' << r.observer_frames << ','
    << csv_num(r.observer_valid_fraction) << ',' << csv_num(r.markers_valid_fraction) << ','
    << csv_num(r.longest_markers_invalid_s) << ',' << csv_num(r.box_moved_m) << ','
    << csv_num(r.box_turned_deg) << ',' << r.placement_attempts << ',' << csv_num(r.start_box.x)
    << ',' << csv_num(r.start_box.y) << ',' << csv_num(r.start_box.theta) << ','
    << csv_num(r.start_goal.x) << ',' << csv_num(r.start_goal.y) << ','
    << csv_field(r.scenario_hash) << ',' << csv_field(r.version);
  return o.str();
}

void write_trace_csv(const TrialTrace& trace, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  const std::size_t n_robots = trace.samples.empty() ? 0 : trace.samples.front().robots.size();
  out << "time_s,obs_a_x,obs_a_y,obs_a_valid,obs_b_x,obs_b_y,obs_b_valid,obs_goal_x,obs_goal_y,obs_"
         "goal_valid,"
         "box_x,box_y,box_theta,marker0_x,marker0_y,marker1_x,marker1_y,goal_x,goal_y";
  for (std::size_t i = 0; i < n_robots; ++i)
    out << ",robot" << i << "_x,robot" << i << "_y,robot" << i << "_theta";
  out << '\n';
  for (const TraceSample& s : trace.samples) {
    out << csv_num(s.time_s);
    for (const PixelPoint* p : {&s.marker_a, &s.marker_b, &s.goal})
      out << ',' << csv_num(p->x_px) << ',' << csv_num(p->y_px) << ',' << (p->valid ? 1 : 0);
    out << ',' << csv_num(s.box.x) << ',' << csv_num(s.box.y) << ',' << csv_num(s.box.theta);
    for (const sim::Vec2& m : s.markers) out << ',' << csv_num(m.x) << ',' << csv_num(m.y);
    out << ',' << csv_num(s.goal_truth.x) << ',' << csv_num(s.goal_truth.y);
    for (std::size_t i = 0; i < n_robots; ++i) {
      const sim::Pose2 p = i < s.robots.size() ? s.robots[i] : sim::Pose2{kNaN, kNaN, kNaN};
      out << ',' << csv_num(p.x) << ',' << csv_num(p.y) << ',' << csv_num(p.theta);
    }
    out << '\n';
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

TrialTrace read_trace_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty trace file");
  const std::size_t columns = split_csv_line(line).size();
  if (columns < 19 || (columns - 19) % 3 != 0)
    throw std::runtime_error(path + ": not a trace file (header)");
  const std::size_t n_robots = (columns - 19) / 3;
  TrialTrace trace;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> c = split_csv_line(line);
    if (c.size() != columns)
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": wrong column count");
    try {
      TraceSample s;
      s.time_s = parse_cell(c[0]);
      PixelPoint* pts[3] = {&s.marker_a, &s.marker_b, &s.goal};
      for (int k = 0; k < 3; ++k) {
        pts[k]->x_px = parse_cell(c[1 + 3 * k]);
        pts[k]->y_px = parse_cell(c[2 + 3 * k]);
        pts[k]->valid = c[3 + 3 * k] == "1";
      }
      s.box = sim::Pose2{parse_cell(c[10]), parse_cell(c[11]), parse_cell(c[12])};
      s.markers[0] = sim::Vec2{parse_cell(c[13]), parse_cell(c[14])};
      s.markers[1] = sim::Vec2{parse_cell(c[15]), parse_cell(c[16])};
      s.goal_truth = sim::Vec2{parse_cell(c[17]), parse_cell(c[18])};
      for (std::size_t i = 0; i < n_robots; ++i)
        s.robots.push_back(sim::Pose2{parse_cell(c[19 + 3 * i]), parse_cell(c[20 + 3 * i]),
                                      parse_cell(c[21 + 3 * i])});
      trace.samples.push_back(std::move(s));
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": bad number: " + e.what());
    }
  }
  return trace;
}

void write_transitions_csv(const std::vector<RobotTransition>& transitions,
                           const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "robot,time_s,from,to,stimulus\n";
  for (const RobotTransition& t : transitions)
    out << t.robot_id << ',' << csv_num(t.transition.time_s) << ','
        << coop::to_string(t.transition.from) << ',' << coop::to_string(t.transition.to) << ','
        << csv_field(t.transition.stimulus) << '\n';
}

std::string json_quote(const std::string& text) {
  return json_string(text);
}

void fsync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw std::runtime_error(path + ": fsync failed: " + std::strerror(errno));
}

void write_file_atomic(const std::string& path, const std::string& text) {
  // Per process: two writers of one record (a worker orphaned by a killed batch, and the resumed
  // batch's) never share a temporary file; the last rename wins with a whole file.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  auto fail = [&](const std::string& what) {
    const std::string why = std::strerror(errno);
    throw std::runtime_error(what + ": " + why);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(tmp + ": cannot write");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      fail(tmp + ": write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) fail(tmp + ": fsync failed");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(path + ": rename failed");
  // The rename itself is durable only once the folder is synced.
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string safe_file_name(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    out += ok ? c : '_';
  }
  return out.empty() ? std::string("unnamed") : out;
}

}  // namespace coop::trial
