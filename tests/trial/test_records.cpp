// The record and trace files: every field through JSON and back, the schema version, the null
// rule for NaN and infinity, old records, and clear errors for bad files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "coop/trial/record.hpp"
#include "temp_dir.hpp"

namespace coop::trial {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string write_lines(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

// Every field set, each to its own value; names that JSON must escape or that are not ASCII.
TrialRecord full_record() {
  TrialRecord r;
  r.scenario = "Versuch Ä — 試験 \"A\"";
  r.scenario_file = "C:\\lab\\\"quoted\" dir/exp\ta.yaml";
  r.trial = 7;
  r.seed = 18446744073709551615ull;  // 2^64 − 1: above what a double holds exactly
  r.outcome = Outcome::kTimeout;
  r.stop_reason = "time limit\nline two, \x01 control";
  r.sim_time_s = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  r.wall_time_s = 1e-300;
  r.observer = MetricSet{1.5, 0.9646, -12.25, 300.125, 1e300};
  r.truth = MetricSet{2.5, 0.97, -13.25, 301.125, 151.0};
  for (int i = 0; i < kBehaviorStateCount; ++i) {
    r.time_share[static_cast<std::size_t>(i)] = 0.01 * (i + 1);
    r.transitions_into[static_cast<std::size_t>(i)] = 3 * i + 1;
  }
  r.transitions_total = 1028;
  r.observer_frames = 1801;
  r.observer_valid_fraction = 0.30038867295946697;
  r.markers_valid_fraction = 0.31;
  r.longest_markers_invalid_s = 629.5;
  r.box_moved_m = 3.34;
  r.box_turned_deg = 50.47;
  r.placement_attempts = 4;
  r.start_box = sim::Pose2{0.75, 0.65, 0.78539816339744828};
  r.start_goal = sim::Pose2{6.25, 1.219, -0.5};
  r.arena_size = sim::Vec2{6.706, 2.438};
  r.box_size = sim::Vec2{0.838, 0.112};
  r.goal_size = sim::Vec2{0.18, 0.173};
  r.scenario_hash = "0123456789abcdef";
  r.version = "v1-2-gabcdef-dirty";
  r.links_counted = true;
  r.observer_link = LinkCounts{1001, 999, 2, 3};
  r.peer_link = LinkCounts{5000000000ull, 4999999999ull, 1, 0};
  return r;
}

void expect_metrics_eq(const MetricSet& a, const MetricSet& b) {
  EXPECT_EQ(a.completion_time_s, b.completion_time_s);
  EXPECT_EQ(a.path_efficiency, b.path_efficiency);
  EXPECT_EQ(a.angular_displacement_deg, b.angular_displacement_deg);
  EXPECT_EQ(a.cumulative_ad_deg, b.cumulative_ad_deg);
  EXPECT_EQ(a.final_distance_mm, b.final_distance_mm);
}

void expect_links_eq(const LinkCounts& a, const LinkCounts& b) {
  EXPECT_EQ(a.sent, b.sent);
  EXPECT_EQ(a.received, b.received);
  EXPECT_EQ(a.dropped, b.dropped);
  EXPECT_EQ(a.stale_stops, b.stale_stops);
}

TEST(RecordFiles, EveryFieldRoundTripsBitForBit) {
  const TrialRecord r = full_record();
  const std::string line = record_to_json(r);
  EXPECT_EQ(line.find('\n'), std::string::npos) << "one line";
  EXPECT_NE(line.find("試験"), std::string::npos) << "UTF-8 kept as is: " << line;
  const TrialRecord b = record_from_json(line, "test");
  EXPECT_EQ(b.scenario, r.scenario);
  EXPECT_EQ(b.scenario_file, r.scenario_file);
  EXPECT_EQ(b.trial, r.trial);
  EXPECT_EQ(b.seed, r.seed);
  EXPECT_EQ(b.outcome, r.outcome);
  EXPECT_EQ(b.stop_reason, r.stop_reason);
  EXPECT_EQ(b.sim_time_s, r.sim_time_s);
  EXPECT_EQ(b.wall_time_s, r.wall_time_s);
  expect_metrics_eq(b.observer, r.observer);
  expect_metrics_eq(b.truth, r.truth);
  EXPECT_EQ(b.time_share, r.time_share);
  EXPECT_EQ(b.transitions_into, r.transitions_into);
  EXPECT_EQ(b.transitions_total, r.transitions_total);
  EXPECT_EQ(b.observer_frames, r.observer_frames);
  EXPECT_EQ(b.observer_valid_fraction, r.observer_valid_fraction);
  EXPECT_EQ(b.markers_valid_fraction, r.markers_valid_fraction);
  EXPECT_EQ(b.longest_markers_invalid_s, r.longest_markers_invalid_s);
  EXPECT_EQ(b.box_moved_m, r.box_moved_m);
  EXPECT_EQ(b.box_turned_deg, r.box_turned_deg);
  EXPECT_EQ(b.placement_attempts, r.placement_attempts);
  for (const auto& [x, y] : {std::pair{b.start_box, r.start_box}, {b.start_goal, r.start_goal}}) {
    EXPECT_EQ(x.x, y.x);
    EXPECT_EQ(x.y, y.y);
    EXPECT_EQ(x.theta, y.theta);
  }
  for (const auto& [x, y] : {std::pair{b.arena_size, r.arena_size},
                             {b.box_size, r.box_size},
                             {b.goal_size, r.goal_size}}) {
    EXPECT_EQ(x.x, y.x);
    EXPECT_EQ(x.y, y.y);
  }
  EXPECT_EQ(b.scenario_hash, r.scenario_hash);
  EXPECT_EQ(b.version, r.version);
  EXPECT_TRUE(b.links_counted);
  expect_links_eq(b.observer_link, r.observer_link);
  expect_links_eq(b.peer_link, r.peer_link);
  // And the whole record again: the same line, the same CSV row.
  EXPECT_EQ(record_to_json(b), line);
  EXPECT_EQ(record_to_csv(b), record_to_csv(r));
}

TEST(RecordFiles, LinkCountsOnlyWhenCounted) {
  TrialRecord r = full_record();
  r.links_counted = false;
  const std::string line = record_to_json(r);
  EXPECT_EQ(line.find("observer_link"), std::string::npos) << line;
  EXPECT_FALSE(record_from_json(line, "test").links_counted);
}

TEST(RecordFiles, NaNAndInfinityAreNullAndReadBackAsNaN) {
  TrialRecord r = full_record();
  r.sim_time_s = kInf;
  r.observer.path_efficiency = -kInf;
  r.truth.final_distance_mm = kNaN;
  r.arena_size.y = kNaN;
  const std::string line = record_to_json(r);
  EXPECT_NE(line.find("\"sim_time_s\":null"), std::string::npos) << line;
  EXPECT_NE(line.find("\"path_efficiency\":null"), std::string::npos) << line;
  EXPECT_NE(line.find("\"arena_size\":[6.706,null]"), std::string::npos) << line;
  const TrialRecord b = record_from_json(line, "test");
  EXPECT_TRUE(std::isnan(b.sim_time_s));
  EXPECT_TRUE(std::isnan(b.observer.path_efficiency));
  EXPECT_TRUE(std::isnan(b.truth.final_distance_mm));
  EXPECT_TRUE(std::isnan(b.arena_size.y));
  EXPECT_EQ(b.arena_size.x, 6.706);
}

TEST(RecordFiles, SchemaVersionComesFirst) {
  EXPECT_EQ(record_to_json(full_record()).rfind("{\"schema_version\":1,\"scenario\":", 0), 0u);
}

// A line as main's string-built writer wrote it before schema_version existed (%.17g numbers,
// integral reals without a point): version 1, every field as it was.
TEST(RecordFiles, ARecordWithoutSchemaVersionIsVersionOne) {
  const std::string old =
      R"({"scenario":"exp_a","scenario_file":"scenarios/exp_a.yaml","trial":2,"seed":1002,)"
      R"("outcome":"success","stop_reason":"box touches goal","sim_time_s":132.40000000000001,)"
      R"("wall_time_s":15.7,"observer":{"completion_time_s":132.40000000000001,)"
      R"("path_efficiency":0.96000000000000002,"angular_displacement_deg":3,)"
      R"("cumulative_ad_deg":null,"final_distance_mm":120},"truth":{"completion_time_s":132,)"
      R"("path_efficiency":0.95,"angular_displacement_deg":4,"cumulative_ad_deg":5,)"
      R"("final_distance_mm":6},"time_share":{"SEARCH":0,"COOPERATIVE PUSH":0.59999999999999998},)"
      R"("transitions_into":{"BACKOFF":7},"transitions_total":12,"observer_frames":300,)"
      R"("observer_valid_fraction":0.98999999999999999,"markers_valid_fraction":0.96999999999999997,)"
      R"("longest_markers_invalid_s":12.5,"box_moved_m":2.75,"box_turned_deg":33.25,)"
      R"("placement_attempts":1,"start_box":{"x":1.8,"y":0.40000000000000002,"theta":0},)"
      R"("start_goal":{"x":1.8,"y":3,"theta":0},"arena_size":[3.6579999999999999,3.3530000000000002],)"
      R"("box_size":[0.83799999999999997,0.112],"goal_size":[0.17999999999999999,0.17299999999999999],)"
      R"("scenario_hash":"0123456789abcdef","version":"v0.9-3-g1234567",)"
      R"("observer_link":{"sent":10,"received":9,"dropped":1,"stale_stops":0},)"
      R"("peer_link":{"sent":20,"received":18,"dropped":2,"stale_stops":1}})";
  const TrialRecord r = record_from_json(old, "old.jsonl:1");
  EXPECT_EQ(r.seed, 1002u);
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
  EXPECT_EQ(r.sim_time_s, 132.4);
  EXPECT_EQ(r.observer.angular_displacement_deg, 3.0);
  EXPECT_TRUE(std::isnan(r.observer.cumulative_ad_deg));
  EXPECT_EQ(r.time_share[static_cast<std::size_t>(BehaviorState::kCooperativePush)], 0.6);
  EXPECT_EQ(r.transitions_into[static_cast<std::size_t>(BehaviorState::kBackoff)], 7);
  EXPECT_EQ(r.start_box.y, 0.4);
  EXPECT_EQ(r.arena_size.x, 3.658);
  EXPECT_EQ(r.version, "v0.9-3-g1234567");
  EXPECT_TRUE(r.links_counted);
  EXPECT_EQ(r.peer_link.stale_stops, 1u);
  // Keys an old record lacks: reals NaN, counts 0, text "".
  const TrialRecord sparse =
      record_from_json(R"({"scenario":"x","trial":0,"seed":1,"outcome":"timeout"})", "old.jsonl:2");
  EXPECT_TRUE(std::isnan(sparse.markers_valid_fraction));
  EXPECT_EQ(sparse.observer_frames, 0);
  EXPECT_EQ(sparse.scenario_hash, "");
  EXPECT_FALSE(sparse.links_counted);
}

// `fn` throws E whose message holds every one of `parts`.
template <class E, class Fn>
void expect_error(Fn fn, std::initializer_list<const char*> parts) {
  try {
    fn();
    ADD_FAILURE() << "expected an error";
  } catch (const E& e) {
    for (const char* p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << p << " in: " << e.what();
  }
}

TEST(RecordFiles, AnUnknownSchemaVersionIsRefusedWithFileAndLine) {
  const test_support::TempDir tmp;
  const auto dir = tmp.path();
  std::string good = record_to_json(full_record());
  std::string newer = good;
  newer.replace(0, std::string("{\"schema_version\":1").size(), "{\"schema_version\":2");
  const std::string path = write_lines(dir / "records.jsonl", good + "\n\n" + newer + "\n");
  expect_error<RecordSchemaError>([&] { read_records_jsonl(path); },
                                  {"records.jsonl:3", "schema_version 2", "reads version 1"});
  std::string text = good;
  text.replace(0, std::string("{\"schema_version\":1").size(), "{\"schema_version\":\"1\"");
  expect_error<RecordSchemaError>([&] { record_from_json(text, "f:9"); }, {"f:9", "\"1\""});
}

TEST(RecordFiles, AnUnknownOutcomeIsAnErrorNamingFileAndLine) {
  EXPECT_THROW(outcome_from_string("sucess"), std::invalid_argument);
  EXPECT_EQ(outcome_from_string("error"), Outcome::kError);
  const test_support::TempDir tmp;
  const auto dir = tmp.path();
  const std::string path =
      write_lines(dir / "trial_0.json", R"({"scenario":"x","trial":0,"seed":1,"outcome":"sucess"})"
                                        "\n");
  expect_error<std::runtime_error>([&] { read_records_jsonl(path); },
                                   {"trial_0.json:1", "'sucess'", "success, timeout or error"});
}

TEST(RecordFiles, BadRecordsNameTheKey) {
  expect_error<std::runtime_error>(
      [] { record_from_json(R"({"scenario":"x","trial":"3","seed":1,"outcome":"error"})", "f:1"); },
      {"f:1", "key 'trial'", "expected an integer"});
  expect_error<std::runtime_error>(
      [] {
        record_from_json(R"({"scenario":"x","trial":3,"seed":1,"outcome":"error",)"
                         R"("observer":{"path_efficiency":"high"}})",
                         "f:2");
      },
      {"f:2", "key 'observer.path_efficiency'", "a number or null"});
  expect_error<std::runtime_error>(
      [] { record_from_json(R"({"scenario":"x","trial":3,"outcome":"error"})", "f:3"); },
      {"f:3", "missing key 'seed'"});
  expect_error<std::runtime_error>(
      [] { record_from_json(R"({"scenario":"x","trial":3,"seed":-1,"outcome":"error"})", "f:4"); },
      {"f:4", "key 'seed'"});
  expect_error<std::runtime_error>([] { record_from_json(R"({"scenario": "x")", "f:5"); },
                                   {"f:5", "bad trial record"});
  expect_error<std::runtime_error>([] { record_from_json("[1, 2]", "f:6"); },
                                   {"f:6", "not a JSON object"});
}

// records.csv keeps its columns: tools that read it by name go on working.
TEST(RecordFiles, RecordsCsvColumnsAreUnchanged) {
  std::string expected = "scenario,trial,seed,outcome,stop_reason,sim_time_s,wall_time_s";
  for (const char* src : {"obs", "gt"})
    for (const char* m : {"completion_time_s", "path_efficiency", "angular_displacement_deg",
                          "cumulative_ad_deg", "final_distance_mm"})
      expected += std::string(",") + src + "_" + m;
  for (const char* prefix : {",share_", ",into_"})
    for (const char* s : {"SEARCH", "APPROACH OBJECT", "REPOSITION", "READY TO PUSH", "ALIGN BOX",
                          "COOPERATIVE PUSH", "BACKOFF", "GO AROUND BOX", "JERK", "STOPPED"})
      expected += std::string(prefix) + s;
  expected +=
      ",transitions_total,observer_frames,observer_valid_fraction,markers_valid_fraction,"
      "longest_markers_invalid_s,box_moved_m,box_turned_deg,placement_attempts,box_x,box_y,"
      "box_theta,goal_x,goal_y,scenario_hash,version";
  EXPECT_EQ(records_csv_header(), expected);
  const std::string row = record_to_csv(full_record());
  EXPECT_EQ(row.rfind("\"Versuch Ä — 試験 \"\"A\"\"\",7,18446744073709551615,timeout,", 0), 0u)
      << row;
  EXPECT_NE(row.find(",0.30000000000000004,1e-300,1.5,"), std::string::npos) << row;
}

TraceSample sample(double t, std::size_t robots) {
  TraceSample s;
  s.time_s = t;
  s.marker_a = PixelPoint{100.25, 200.5, true};
  s.marker_b = PixelPoint{kNaN, kNaN, false};
  s.goal = PixelPoint{900, 100, true};
  s.box = sim::Pose2{1.8, 0.4, 0.1};
  s.markers = {sim::Vec2{2.15, 0.4}, sim::Vec2{1.45, 0.4}};
  s.goal_truth = sim::Vec2{1.8, 3.0};
  for (std::size_t i = 0; i < robots; ++i) s.robots.push_back(sim::Pose2{0.1 * i, 0.2, 1.57});
  return s;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(TraceFiles, HeaderAndRowsAreTheDocumentedColumns) {
  const test_support::TempDir tmp;
  const auto dir = tmp.path();
  TrialTrace t;
  t.samples = {sample(0, 2), sample(0.5, 1)};  // the second lacks a robot: empty cells
  const std::string path = (dir / "trace.csv").string();
  write_trace_csv(t, path);
  EXPECT_EQ(
      slurp(path),
      "time_s,obs_a_x,obs_a_y,obs_a_valid,obs_b_x,obs_b_y,obs_b_valid,obs_goal_x,obs_goal_y,"
      "obs_goal_valid,box_x,box_y,box_theta,marker0_x,marker0_y,marker1_x,marker1_y,goal_x,"
      "goal_y,robot0_x,robot0_y,robot0_theta,robot1_x,robot1_y,robot1_theta\n"
      "0,100.25,200.5,1,,,0,900,100,1,1.8,0.40000000000000002,0.10000000000000001,2."
      "1499999999999999,"
      "0.40000000000000002,1.45,0.40000000000000002,1.8,3,0,0.20000000000000001,1.5700000000000001,"
      "0.10000000000000001,0.20000000000000001,1.5700000000000001\n"
      "0.5,100.25,200.5,1,,,0,900,100,1,1.8,0.40000000000000002,0.10000000000000001,2."
      "1499999999999999,"
      "0.40000000000000002,1.45,0.40000000000000002,1.8,3,0,0.20000000000000001,1.5700000000000001,"
      ",,\n");
  const TrialTrace back = read_trace_csv(path);
  ASSERT_EQ(back.samples.size(), 2u);
  EXPECT_EQ(back.samples[0].marker_a.x_px, 100.25);
  EXPECT_FALSE(back.samples[0].marker_b.valid);
  EXPECT_TRUE(std::isnan(back.samples[0].marker_b.x_px));
  EXPECT_EQ(back.samples[0].markers[1].x, 1.45);
  ASSERT_EQ(back.samples[1].robots.size(), 2u);
  EXPECT_EQ(back.samples[0].robots[1].x, 0.1);
  EXPECT_TRUE(std::isnan(back.samples[1].robots[1].theta));
}

TEST(TraceFiles, BadTracesNameFileLineAndColumn) {
  const test_support::TempDir tmp;
  const auto dir = tmp.path();
  TrialTrace t;
  t.samples = {sample(0, 1), sample(0.5, 1)};
  const std::string path = (dir / "trace.csv").string();
  write_trace_csv(t, path);
  const std::string good = slurp(path);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    return write_lines(dir / "bad.csv", text);
  };
  // Columns swapped: the count is right, the names are not.
  expect_error<std::runtime_error>([&] { read_trace_csv(with("box_x,box_y", "box_y,box_x")); },
                                   {"bad.csv:1", "column 11 is 'box_y', expected 'box_x'"});
  expect_error<std::runtime_error>([&] { read_trace_csv(with("\n0.5,100.25", "\n0.5x,100.25")); },
                                   {"bad.csv:3", "column 'time_s'", "'0.5x' is not a number"});
  expect_error<std::runtime_error>([&] { read_trace_csv(with(",,0,900", ",,yes,900")); },
                                   {"bad.csv:2", "column 'obs_b_valid'"});
  expect_error<std::runtime_error>([&] { read_trace_csv(with("\n0.5,", "\n0.5,1,")); },
                                   {"bad.csv:3", "columns, expected"});
}

TEST(TraceFiles, AWriteThatFailsIsAnError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  TrialTrace t;
  for (int i = 0; i < 2000; ++i) t.samples.push_back(sample(i, 2));
  expect_error<std::runtime_error>([&] { write_trace_csv(t, "/dev/full"); },
                                   {"/dev/full", "write failed"});
  const std::vector<RobotTransition> transitions(
      1, RobotTransition{0, Transition{1.5, BehaviorState::kSearch, BehaviorState::kBackoff, "x"}});
  expect_error<std::runtime_error>([&] { write_transitions_csv(transitions, "/dev/full"); },
                                   {"/dev/full", "write failed"});
  const test_support::TempDir tmp;
  expect_error<std::runtime_error>([&] { write_trace_csv(t, (tmp / "no_dir" / "t.csv").string()); },
                                   {"cannot write"});
}

}  // namespace
}  // namespace coop::trial
