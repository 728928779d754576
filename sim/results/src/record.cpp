#include "coop/trial/record.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <nlohmann/json.hpp>

namespace coop::trial {
namespace {

// Keys keep the order they were written in, so a record reads top to bottom as the table below.
using Json = nlohmann::ordered_json;

// What records.jsonl and trial_K.json carry; a record without the key is version 1 (written
// before the key existed, with the same fields).
constexpr int kSchemaVersion = 1;

// --- The record table. ---

// Where one field of a TrialRecord goes: its JSON key (inside object or array `group` when that
// is set; an array element when `key` is null) and its records.csv column ("" = not in the CSV).
struct Field {
  const char* group;
  const char* key;
  int index;
  std::string csv;
  bool required;
};

constexpr bool kRequired = true;

Field top(const char* key, bool required = false) {
  return Field{nullptr, key, -1, key, required};
}
Field json_only(const char* key) {
  return Field{nullptr, key, -1, "", false};
}
Field member(const char* group, const char* key, std::string csv) {
  return Field{group, key, -1, std::move(csv), false};
}
Field element(const char* group, int index) {
  return Field{group, nullptr, index, "", false};
}

const char* state_name(int i) {
  return coop::to_string(static_cast<BehaviorState>(i));
}

template <class Metrics, class Visit>
void metric_fields(Metrics& m, const char* group, const std::string& prefix, Visit& f) {
  for (auto [key, value] : {std::pair{"completion_time_s", &m.completion_time_s},
                            std::pair{"path_efficiency", &m.path_efficiency},
                            std::pair{"angular_displacement_deg", &m.angular_displacement_deg},
                            std::pair{"cumulative_ad_deg", &m.cumulative_ad_deg},
                            std::pair{"final_distance_mm", &m.final_distance_mm}})
    f(member(group, key, prefix + key), *value);
}

template <class Links, class Visit>
void link_fields(Links& c, const char* group, Visit& f) {
  f(member(group, "sent", ""), c.sent);
  f(member(group, "received", ""), c.received);
  f(member(group, "dropped", ""), c.dropped);
  f(member(group, "stale_stops", ""), c.stale_stops);
}

// Every field of a record, once, in file order: the JSON writer and reader and the records.csv
// writer all walk this. `Record` is TrialRecord or const TrialRecord.
template <class Record, class Visit>
void for_each_field(Record& r, Visit&& f) {
  f(top("scenario", kRequired), r.scenario);
  f(json_only("scenario_file"), r.scenario_file);
  f(top("trial", kRequired), r.trial);
  f(top("seed", kRequired), r.seed);
  f(top("outcome", kRequired), r.outcome);
  f(top("stop_reason"), r.stop_reason);
  f(top("sim_time_s"), r.sim_time_s);
  f(top("wall_time_s"), r.wall_time_s);
  metric_fields(r.observer, "observer", "obs_", f);
  metric_fields(r.truth, "truth", "gt_", f);
  for (int i = 0; i < kBehaviorStateCount; ++i)
    f(member("time_share", state_name(i), std::string("share_") + state_name(i)),
      r.time_share[static_cast<std::size_t>(i)]);
  for (int i = 0; i < kBehaviorStateCount; ++i)
    f(member("transitions_into", state_name(i), std::string("into_") + state_name(i)),
      r.transitions_into[static_cast<std::size_t>(i)]);
  f(top("transitions_total"), r.transitions_total);
  f(top("observer_frames"), r.observer_frames);
  f(top("observer_valid_fraction"), r.observer_valid_fraction);
  f(top("markers_valid_fraction"), r.markers_valid_fraction);
  f(top("longest_markers_invalid_s"), r.longest_markers_invalid_s);
  f(top("box_moved_m"), r.box_moved_m);
  f(top("box_turned_deg"), r.box_turned_deg);
  f(top("placement_attempts"), r.placement_attempts);
  f(member("start_box", "x", "box_x"), r.start_box.x);
  f(member("start_box", "y", "box_y"), r.start_box.y);
  f(member("start_box", "theta", "box_theta"), r.start_box.theta);
  f(member("start_goal", "x", "goal_x"), r.start_goal.x);
  f(member("start_goal", "y", "goal_y"), r.start_goal.y);
  f(member("start_goal", "theta", ""), r.start_goal.theta);
  for (auto [group, size] :
       {std::pair{"arena_size", &r.arena_size}, std::pair{"box_size", &r.box_size},
        std::pair{"goal_size", &r.goal_size}}) {
    f(element(group, 0), size->x);
    f(element(group, 1), size->y);
  }
  f(top("scenario_hash"), r.scenario_hash);
  f(top("version"), r.version);
  // Present only when counted (the reader sets links_counted from the file first).
  if (r.links_counted) {
    link_fields(r.observer_link, "observer_link", f);
    link_fields(r.peer_link, "peer_link", f);
  }
  if (r.pushes_counted) f(json_only("pushes"), r.pushes);
}

std::string field_name(const Field& f) {
  if (!f.group) return f.key;
  return std::string(f.group) +
         (f.key ? std::string(".") + f.key : "[" + std::to_string(f.index) + "]");
}

// --- JSON (nlohmann). NaN and ±infinity are written as null and read back as NaN. ---

Json to_json_value(const std::string& v) {
  return v;
}
Json to_json_value(Outcome v) {
  return to_string(v);
}
template <class Number>
Json to_json_value(Number v) {
  return v;  // nlohmann writes a non-finite double as null
}

struct JsonWriter {
  Json& j;
  template <class T>
  void operator()(const Field& f, const T& value) {
    Json& parent = f.group ? j[f.group] : j;
    (f.key ? parent[f.key] : parent[static_cast<std::size_t>(f.index)]) = to_json_value(value);
  }
};

[[noreturn]] void wrong_type(const Field& f, const char* expected, const Json& v) {
  throw std::runtime_error("key '" + field_name(f) + "': expected " + expected + ", found " +
                           v.dump(-1, ' ', false, Json::error_handler_t::replace));
}

void from_json_value(const Field& f, const Json& v, std::string& out) {
  if (!v.is_string()) wrong_type(f, "a string", v);
  out = v.get<std::string>();
}
void from_json_value(const Field& f, const Json& v, Outcome& out) {
  if (!v.is_string()) wrong_type(f, "an outcome string", v);
  out = outcome_from_string(v.get<std::string>());
}
void from_json_value(const Field& f, const Json& v, double& out) {
  if (v.is_null()) {
    out = kNaN;
  } else if (v.is_number()) {
    out = v.get<double>();
  } else {
    wrong_type(f, "a number or null", v);
  }
}
void from_json_value(const Field& f, const Json& v, int& out) {
  if (!v.is_number_integer()) wrong_type(f, "an integer", v);
  const std::int64_t n = v.get<std::int64_t>();
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > std::numeric_limits<int>::max())
    wrong_type(f, "an integer in range", v);
  if (n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max())
    wrong_type(f, "an integer in range", v);
  out = static_cast<int>(n);
}
void from_json_value(const Field& f, const Json& v, std::uint64_t& out) {
  if (!v.is_number_unsigned()) wrong_type(f, "a non-negative integer", v);
  out = v.get<std::uint64_t>();
}

// A key the record lacks: required ones are an error; numbers become NaN (reals) or 0 (counts),
// text "", as in records written before the field existed.
template <class T>
void missing(const Field& f, T& out) {
  if (f.required) throw std::runtime_error("missing key '" + field_name(f) + "'");
  if constexpr (std::is_same_v<T, double>)
    out = kNaN;
  else
    out = T{};
}

struct JsonReader {
  const Json& j;
  template <class T>
  void operator()(const Field& f, T& out) {
    const Json* parent = &j;
    if (f.group) {
      const auto it = j.find(f.group);
      parent = it == j.end() ? nullptr : &*it;
    }
    const Json* v = nullptr;
    if (parent && f.key && parent->is_object()) {
      const auto it = parent->find(f.key);
      if (it != parent->end()) v = &*it;
    } else if (parent && !f.key && parent->is_array() &&
               static_cast<std::size_t>(f.index) < parent->size()) {
      v = &(*parent)[static_cast<std::size_t>(f.index)];
    } else if (parent && !parent->is_null()) {
      wrong_type(Field{nullptr, f.group, -1, "", false}, f.key ? "an object" : "an array", *parent);
    }
    if (v)
      from_json_value(f, *v, out);
    else
      missing(f, out);
  }
};

std::string dump(const Json& j) {
  // Bytes that are not UTF-8 (a path from a foreign file system) become U+FFFD rather than
  // costing the record.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

// --- CSV. ---

std::string csv_num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_cell(const std::string& v) {
  return csv_field(v);
}
std::string csv_cell(Outcome v) {
  return to_string(v);
}
std::string csv_cell(double v) {
  return csv_num(v);
}
template <class Integer>
std::string csv_cell(Integer v) {
  return std::to_string(v);
}

// Writes `text` to `path`; throws naming the path if any byte did not reach the file.
void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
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

double parse_real(const std::string& s) {
  if (s.empty()) return kNaN;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE)
    throw std::runtime_error("'" + s + "' is not a number");
  return v;
}

// --- The trace table: one row per Observer frame. ---

// A trace column: `name`, or "robot<robot>_<name>" for a robot's pose.
struct Column {
  const char* name;
  int robot;
};

std::string column_name(const Column& c) {
  return c.robot < 0 ? c.name : "robot" + std::to_string(c.robot) + "_" + c.name;
}

template <class Point, class Visit>
void point_columns(Point& p, const char* x, const char* y, const char* valid, Visit& f) {
  f(Column{x, -1}, p.x_px);
  f(Column{y, -1}, p.y_px);
  f(Column{valid, -1}, p.valid);
}

// Every column of a trace row, in file order; `Sample` is TraceSample or const TraceSample and
// holds exactly `robots` poses.
template <class Sample, class Visit>
void for_each_column(Sample& s, Visit&& f) {
  f(Column{"time_s", -1}, s.time_s);
  point_columns(s.marker_a, "obs_a_x", "obs_a_y", "obs_a_valid", f);
  point_columns(s.marker_b, "obs_b_x", "obs_b_y", "obs_b_valid", f);
  point_columns(s.goal, "obs_goal_x", "obs_goal_y", "obs_goal_valid", f);
  f(Column{"box_x", -1}, s.box.x);
  f(Column{"box_y", -1}, s.box.y);
  f(Column{"box_theta", -1}, s.box.theta);
  f(Column{"marker0_x", -1}, s.markers[0].x);
  f(Column{"marker0_y", -1}, s.markers[0].y);
  f(Column{"marker1_x", -1}, s.markers[1].x);
  f(Column{"marker1_y", -1}, s.markers[1].y);
  f(Column{"goal_x", -1}, s.goal_truth.x);
  f(Column{"goal_y", -1}, s.goal_truth.y);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const int id = static_cast<int>(i);
    f(Column{"x", id}, s.robots[i].x);
    f(Column{"y", id}, s.robots[i].y);
    f(Column{"theta", id}, s.robots[i].theta);
  }
}

std::string trace_header(std::size_t robots) {
  TraceSample s;
  s.robots.resize(robots);
  std::string h;
  for_each_column(
      s, [&](const Column& c, const auto&) { h += (h.empty() ? "" : ",") + column_name(c); });
  return h;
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
  for (Outcome o : {Outcome::kSuccess, Outcome::kTimeout, Outcome::kError})
    if (text == to_string(o)) return o;
  throw std::invalid_argument("unknown outcome '" + text + "' (success, timeout or error)");
}

std::string record_to_json(const TrialRecord& r) {
  Json j;
  j["schema_version"] = kSchemaVersion;
  for_each_field(r, JsonWriter{j});
  return dump(j);
}

TrialRecord record_from_json(const std::string& line, const std::string& where) {
  Json j;
  try {
    j = Json::parse(line);
  } catch (const Json::parse_error& e) {
    throw std::runtime_error(where + ": bad trial record: " + e.what());
  }
  if (!j.is_object()) throw std::runtime_error(where + ": bad trial record: not a JSON object");
  const auto version = j.find("schema_version");
  if (version != j.end() && !(version->is_number_integer() && *version == kSchemaVersion))
    throw RecordSchemaError(where + ": trial record has schema_version " + dump(*version) +
                            "; this build reads version " + std::to_string(kSchemaVersion) +
                            " (records from another coop version?)");
  TrialRecord r;
  try {
    r.links_counted = j.contains("observer_link");
    r.pushes_counted = j.contains("pushes");
    for_each_field(r, JsonReader{j});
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
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return out;
}

std::string records_csv_header() {
  const TrialRecord blank;
  std::string h;
  for_each_field(blank, [&](const Field& f, const auto&) {
    if (!f.csv.empty()) h += (h.empty() ? "" : ",") + f.csv;
  });
  return h;
}

std::string record_to_csv(const TrialRecord& r) {
  std::string row;
  bool first = true;
  for_each_field(r, [&](const Field& f, const auto& value) {
    if (f.csv.empty()) return;
    if (!first) row += ',';
    row += csv_cell(value);
    first = false;
  });
  return row;
}

void write_trace_csv(const TrialTrace& trace, const std::string& path) {
  const std::size_t n_robots = trace.samples.empty() ? 0 : trace.samples.front().robots.size();
  std::string text = trace_header(n_robots) + '\n';
  TraceSample padded;
  for (const TraceSample& s : trace.samples) {
    // Every row has the first sample's robots; one that lacks some gets NaN (empty cells).
    const TraceSample* row = &s;
    if (s.robots.size() != n_robots) {
      padded = s;
      padded.robots.resize(n_robots, sim::Pose2{kNaN, kNaN, kNaN});
      row = &padded;
    }
    bool first = true;
    for_each_column(*row, [&](const Column&, const auto& value) {
      if (!first) text += ',';
      first = false;
      if constexpr (std::is_same_v<std::decay_t<decltype(value)>, bool>)
        text += value ? '1' : '0';
      else
        text += csv_num(value);
    });
    text += '\n';
  }
  write_text(path, text);
}

TrialTrace read_trace_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty trace file");
  const std::vector<std::string> header = split_csv_line(line);
  const std::size_t fixed = split_csv_line(trace_header(0)).size();
  if (header.size() < fixed || (header.size() - fixed) % 3 != 0)
    throw std::runtime_error(path + ":1: not a trace file: " + std::to_string(header.size()) +
                             " columns");
  const std::size_t n_robots = (header.size() - fixed) / 3;
  const std::vector<std::string> expected = split_csv_line(trace_header(n_robots));
  for (std::size_t k = 0; k < expected.size(); ++k)
    if (header[k] != expected[k])
      throw std::runtime_error(path + ":1: not a trace file: column " + std::to_string(k + 1) +
                               " is '" + header[k] + "', expected '" + expected[k] + "'");
  TrialTrace trace;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    const std::string where = path + ":" + std::to_string(line_no);
    if (cells.size() != header.size())
      throw std::runtime_error(where + ": " + std::to_string(cells.size()) + " columns, expected " +
                               std::to_string(header.size()));
    TraceSample s;
    s.robots.resize(n_robots);
    std::size_t k = 0;
    for_each_column(s, [&](const Column& c, auto& value) {
      const std::string& cell = cells[k++];
      try {
        if constexpr (std::is_same_v<std::decay_t<decltype(value)>, bool>) {
          if (cell != "0" && cell != "1") throw std::runtime_error("'" + cell + "' is not 0 or 1");
          value = cell == "1";
        } else {
          value = parse_real(cell);
        }
      } catch (const std::exception& e) {
        throw std::runtime_error(where + ": column '" + column_name(c) + "': " + e.what());
      }
    });
    trace.samples.push_back(std::move(s));
  }
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return trace;
}

void write_transitions_csv(const std::vector<RobotTransition>& transitions,
                           const std::string& path) {
  std::string text = "robot,time_s,from,to,stimulus\n";
  for (const RobotTransition& t : transitions)
    text += std::to_string(t.robot_id) + ',' + csv_num(t.transition.time_s) + ',' +
            coop::to_string(t.transition.from) + ',' + coop::to_string(t.transition.to) + ',' +
            csv_field(t.transition.stimulus) + '\n';
  write_text(path, text);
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
