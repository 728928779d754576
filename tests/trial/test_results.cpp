// Records, traces, summaries and plots, on synthetic trials with known numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "coop/trial/plots.hpp"
#include "coop/trial/record.hpp"
#include "coop/trial/stats.hpp"
#include "coop/trial/summary.hpp"
#include "temp_dir.hpp"

namespace coop::trial {
namespace {

TrialRecord synthetic(const std::string& scenario, int trial, double time_s, Outcome outcome) {
  TrialRecord r;
  r.scenario = scenario;
  r.scenario_file = "scenarios/" + scenario + ".yaml";
  r.trial = trial;
  r.seed = 100 + static_cast<std::uint64_t>(trial);
  r.outcome = outcome;
  r.stop_reason = outcome == Outcome::kSuccess ? "box touches goal" : "time limit, \"quoted\"";
  r.sim_time_s = time_s;
  r.wall_time_s = time_s / 60.0;
  r.observer =
      MetricSet{time_s, 0.95 + 0.01 * trial, 10.0 + trial, 100.0 + 3 * trial, 150.0 + 20 * trial};
  r.truth = MetricSet{time_s, 0.96, 11.0, 101.0, kNaN};
  r.time_share[static_cast<std::size_t>(BehaviorState::kCooperativePush)] = 0.6;
  r.time_share[static_cast<std::size_t>(BehaviorState::kBackoff)] = 0.4;
  r.transitions_into[static_cast<std::size_t>(BehaviorState::kBackoff)] = 7;
  r.transitions_total = 12 + trial;
  r.observer_frames = 300;
  r.observer_valid_fraction = 0.99;
  r.markers_valid_fraction = 0.97;
  r.longest_markers_invalid_s = 12.5;
  r.box_moved_m = 2.75;
  r.box_turned_deg = 33.25;
  r.placement_attempts = 1;
  r.start_box = sim::Pose2{1.8, 0.4, 0.0};
  r.start_goal = sim::Pose2{1.8, 3.0, 0.0};
  r.arena_size = sim::Vec2{3.658, 3.353};
  r.box_size = sim::Vec2{0.838, 0.112};
  r.goal_size = sim::Vec2{0.18, 0.173};
  return r;
}

TrialTrace straight_trace(double x0, double y0, double y1, int n) {
  TrialTrace t;
  for (int i = 0; i < n; ++i) {
    TraceSample s;
    s.time_s = i;
    const double y = y0 + (y1 - y0) * i / (n - 1);
    s.box = sim::Pose2{x0 + 0.05 * std::sin(i * 0.5), y, 0.02 * i};
    s.marker_a = PixelPoint{100.0 + i, 200.5, true};
    s.marker_b = PixelPoint{300.0 + i, 201.25, i % 3 != 0};
    s.goal = PixelPoint{900.0, 100.0, true};
    s.markers = {sim::Vec2{x0 + 0.35, y}, sim::Vec2{x0 - 0.35, y}};
    s.goal_truth = sim::Vec2{1.8, 3.0};
    s.robots = {sim::Pose2{x0 - 0.3, y - 0.13, 1.57}, sim::Pose2{x0 + 0.3, y - 0.13, 1.57}};
    t.samples.push_back(s);
  }
  return t;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Records, JsonRoundTripKeepsEveryField) {
  const TrialRecord r = synthetic("Exp A", 3, 167.14, Outcome::kTimeout);
  const TrialRecord back = record_from_json(record_to_json(r), "test");
  EXPECT_EQ(back.scenario, r.scenario);
  EXPECT_EQ(back.trial, 3);
  EXPECT_EQ(back.seed, 103u);
  EXPECT_EQ(back.outcome, Outcome::kTimeout);
  EXPECT_EQ(back.stop_reason, r.stop_reason);
  EXPECT_EQ(back.sim_time_s, r.sim_time_s);  // bit exact: %.17g
  EXPECT_EQ(back.observer.path_efficiency, r.observer.path_efficiency);
  EXPECT_TRUE(std::isnan(back.truth.final_distance_mm));
  EXPECT_EQ(back.time_share, r.time_share);
  EXPECT_EQ(back.transitions_into, r.transitions_into);
  EXPECT_EQ(back.transitions_total, r.transitions_total);
  EXPECT_EQ(back.start_goal.y, 3.0);
  EXPECT_EQ(back.box_size.x, 0.838);
  EXPECT_EQ(back.markers_valid_fraction, r.markers_valid_fraction);
  EXPECT_EQ(back.longest_markers_invalid_s, r.longest_markers_invalid_s);
  EXPECT_EQ(back.box_moved_m, r.box_moved_m);
  EXPECT_EQ(back.box_turned_deg, r.box_turned_deg);
}

TEST(Records, BadJsonNamesWhere) {
  try {
    record_from_json("{\"scenario\": \"x\"", "results/records.jsonl:7");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("records.jsonl:7"), std::string::npos) << e.what();
  }
}

TEST(Records, CsvRowMatchesHeader) {
  const std::string header = records_csv_header();
  const std::string row = record_to_csv(synthetic("A", 1, 10, Outcome::kSuccess));
  auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EXPECT_EQ(commas(header), commas(row));
  // A field with a comma or a quote is quoted.
  const std::string timeout_row = record_to_csv(synthetic("A", 1, 10, Outcome::kTimeout));
  EXPECT_NE(timeout_row.find("\"time limit, \"\"quoted\"\"\""), std::string::npos) << timeout_row;
}

TEST(Records, TraceRoundTrip) {
  const test_support::TempDir tmp;
  const auto dir = tmp.path();
  const TrialTrace t = straight_trace(1.8, 0.4, 2.8, 20);
  const std::string path = (dir / "trace.csv").string();
  write_trace_csv(t, path);
  const TrialTrace back = read_trace_csv(path);
  ASSERT_EQ(back.samples.size(), t.samples.size());
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    EXPECT_EQ(back.samples[i].box.x, t.samples[i].box.x);
    EXPECT_EQ(back.samples[i].marker_b.valid, t.samples[i].marker_b.valid);
    EXPECT_EQ(back.samples[i].marker_b.y_px, t.samples[i].marker_b.y_px);
    ASSERT_EQ(back.samples[i].robots.size(), 2u);
    EXPECT_EQ(back.samples[i].robots[1].theta, t.samples[i].robots[1].theta);
  }
}

TEST(Summary, MeanAndSampleSd) {
  const Stat s = stat_of({1.0, 2.0, 3.0, 4.0, kNaN});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.sd, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_TRUE(std::isnan(stat_of({7.0}).sd));
}

TEST(Summary, OnlySuccessfulTrialsEnterTheMetrics) {
  std::vector<TrialRecord> recs = {
      synthetic("Exp A", 0, 100, Outcome::kSuccess), synthetic("Exp A", 1, 200, Outcome::kSuccess),
      synthetic("Exp A", 2, 600, Outcome::kTimeout), synthetic("Exp B", 0, 50, Outcome::kSuccess)};
  recs.push_back(synthetic("Exp B", 1, 0, Outcome::kError));
  const auto sums = summarise(recs);
  ASSERT_EQ(sums.size(), 2u);
  EXPECT_EQ(sums[0].scenario, "Exp A");
  EXPECT_EQ(sums[0].trials, 3);
  EXPECT_EQ(sums[0].successes, 2);
  EXPECT_EQ(sums[0].timeouts, 1);
  EXPECT_DOUBLE_EQ(sums[0].observer.completion_time_s.mean, 150.0);
  EXPECT_NEAR(sums[0].observer.completion_time_s.sd, std::sqrt(5000.0), 1e-9);
  EXPECT_EQ(sums[1].errors, 1);
  EXPECT_DOUBLE_EQ(sums[0].time_share[static_cast<std::size_t>(BehaviorState::kCooperativePush)],
                   0.6);

  const std::string md = summary_markdown(sums, "Results");
  EXPECT_NE(md.find("| Exp A mean (2 trials) | 150.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Exp A | 3 | 2 | 1 | 0 | 66.7 % |"), std::string::npos) << md;
  const std::string csv = summary_csv(sums);
  EXPECT_NE(csv.find("Exp A,3,2,0.6666666667,observer,completion_time_s,2,150,70.71067812"),
            std::string::npos)
      << csv;
}

TEST(Summary, ObserverValidityAndBoxMotionOverEveryTrialThatRan) {
  // Two trials that ran (one timed out) and one error: the error does not count; the worst trial
  // is the lowest validity and the longest gap; a record from before the fields (NaN) is skipped.
  std::vector<TrialRecord> recs = {
      synthetic("C", 0, 100, Outcome::kSuccess), synthetic("C", 1, 900, Outcome::kTimeout),
      synthetic("C", 2, 0, Outcome::kError), synthetic("C", 3, 300, Outcome::kSuccess)};
  recs[0].markers_valid_fraction = 1.0, recs[0].longest_markers_invalid_s = 0.0;
  recs[1].markers_valid_fraction = 0.5, recs[1].longest_markers_invalid_s = 400.0;
  recs[2].markers_valid_fraction = 0.0, recs[2].longest_markers_invalid_s = 900.0;
  recs[3].markers_valid_fraction = kNaN, recs[3].longest_markers_invalid_s = kNaN;
  recs[0].box_moved_m = 4.0, recs[1].box_moved_m = 2.0, recs[3].box_moved_m = 3.0;
  const auto sums = summarise(recs);
  ASSERT_EQ(sums.size(), 1u);
  EXPECT_DOUBLE_EQ(sums[0].markers_valid.mean, 0.75);
  EXPECT_DOUBLE_EQ(sums[0].worst_markers_valid, 0.5);
  EXPECT_DOUBLE_EQ(sums[0].worst_longest_invalid_s, 400.0);
  EXPECT_DOUBLE_EQ(sums[0].box_moved_m.mean, 3.0);
  const std::string md = summary_markdown(sums, "Results");
  EXPECT_NE(md.find("| C | 75.0 ± 35.4 | 50.0 | 200.0 ± 282.8 | 400.0 | 3.00 ± 1.00 |"),
            std::string::npos)
      << md;
  // The success rate leaves the error out: 2 of the 3 trials that ran.
  EXPECT_NE(summary_csv(sums).find("C,4,2,0.6666666667,trial,markers_valid_fraction,2,0.75,"),
            std::string::npos)
      << summary_csv(sums);
  EXPECT_NEAR(success_rate(sums[0]), 2.0 / 3.0, 1e-12);
  EXPECT_NE(md.find("| C | 4 | 2 | 1 | 1 | 66.7 % |"), std::string::npos) << md;
}

TEST(Summary, RecordsFileRoundTripGivesTheSameSummary) {
  const test_support::TempDir tmp;
  const auto dir = tmp.path();
  std::vector<TrialRecord> recs;
  for (int i = 0; i < 5; ++i)
    recs.push_back(synthetic("Exp B", i, 100 + 10 * i, Outcome::kSuccess));
  {
    std::ofstream out(dir / "records.jsonl");
    for (const TrialRecord& r : recs) out << record_to_json(r) << "\n\n";
  }
  const auto back = read_records_jsonl((dir / "records.jsonl").string());
  EXPECT_EQ(summary_markdown(summarise(back), "x"), summary_markdown(summarise(recs), "x"));
}

TEST(Plots, WritesEachScenariosFigureDataAndDrawsThem) {
  const test_support::TempDir tmp;
  const auto dir = tmp.path();
  std::vector<PlotTrial> trials;
  for (int i = 0; i < 6; ++i) {
    PlotTrial t{synthetic("Exp E", i, 100 + 10 * i, i == 5 ? Outcome::kTimeout : Outcome::kSuccess),
                straight_trace(0.8 + 0.4 * i, 0.4, 2.6 + 0.05 * i, 40)};
    t.record.time_share[static_cast<std::size_t>(BehaviorState::kSearch)] = 0.2;
    trials.push_back(t);
  }
  trials.push_back({synthetic("Exp E", 6, 5, Outcome::kError), {}});  // errors are not drawn
  const std::string plots = (dir / "plots").string();
  const auto figures = write_plot_data(trials, plots);
  ASSERT_EQ(figures.size(), 3u);  // box paths, histogram, robot paths (searching robots)
  const std::string trials_csv = read_text(dir / "plots" / "data" / "Exp_E_trials.csv");
  EXPECT_EQ(std::count(trials_csv.begin(), trials_csv.end(), '\n'), 7) << trials_csv;  // + header
  // 40 samples 5 cm apart: none thinned; the box and two robots each.
  const std::string paths = read_text(dir / "plots" / "data" / "Exp_E_paths.csv");
  EXPECT_EQ(std::count(paths.begin(), paths.end(), '\n'), 1 + 6 * 40 * 3);
  const auto pngs = draw_plots(require_plot_tool(), {plots}, figures);
  ASSERT_EQ(pngs.size(), 3u);
  for (const std::string& f : pngs) {
    const cv::Mat img = cv::imread(f);
    ASSERT_FALSE(img.empty()) << f;
    EXPECT_EQ(img.cols, kFigureWidthPx) << f;
    EXPECT_EQ(img.rows, kFigureHeightPx) << f;
    if (f.find("_paths.png") == std::string::npos) continue;
    EXPECT_NE(
        read_text(std::filesystem::path(f).replace_extension(".svg")).find("trial 5 (timeout)"),
        std::string::npos)
        << f;
  }
}

TEST(Summary, ThesisTablesBesideExperimentsAAndBOnly) {
  // exp_a's mean time 160 s is within Table I's SD (167.14 ± 67.41); exp_b's 300 s is not
  // within Table II's (141.57 ± 48.00); another scenario gets no thesis rows.
  const std::vector<TrialRecord> recs = {
      synthetic("exp_a", 0, 150, Outcome::kSuccess), synthetic("exp_a", 1, 170, Outcome::kSuccess),
      synthetic("exp_b", 0, 300, Outcome::kSuccess), synthetic("study", 0, 100, Outcome::kSuccess)};
  const std::string md = summary_markdown(summarise(recs), "x");
  EXPECT_NE(md.find("| exp_a thesis Table I mean | 167.14 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| exp_b thesis Table II SD | 48.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| exp_a simulated mean | 160.00 ✓ |"), std::string::npos) << md;
  EXPECT_NE(md.find("| exp_b simulated mean | 300.00 ✗ |"), std::string::npos) << md;
  EXPECT_EQ(md.find("study thesis"), std::string::npos) << md;
  EXPECT_EQ(thesis_table("exp_c"), nullptr);
}

TEST(Summary, ThesisPathEfficiencyIsJudgedWithinThreeHundredths) {
  // Table II's PE is 0.9646 ± 0.0216: 0.935 is outside one SD but within the bar's 0.03; 0.930
  // is outside both.
  for (const double pe : {0.935, 0.930}) {
    TrialRecord r = synthetic("exp_b", 0, 150, Outcome::kSuccess);
    r.observer.path_efficiency = pe;
    const std::string md = summary_markdown(summarise({r}), "x");
    const std::string cell = pe > 0.932 ? "| 0.9350 ✓ |" : "| 0.9300 ✗ |";
    EXPECT_NE(md.find(cell), std::string::npos) << md;
  }
}

TEST(Records, AtomicWriteReplacesWholeAndLeavesNoTemporary) {
  const test_support::TempDir tmp;
  const std::filesystem::path dir = tmp.path();
  const std::string path = (dir / "trial_0.json").string();
  write_file_atomic(path, "old\n");
  write_file_atomic(path, "new record\n");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "new record\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1) << "a temporary left";
  EXPECT_THROW(write_file_atomic((dir / "no_such_dir" / "x.json").string(), "x"),
               std::runtime_error);
  // The new record fields round-trip.
  TrialRecord r = synthetic("exp_a", 2, 120, Outcome::kSuccess);
  r.scenario_hash = "0123456789abcdef";
  r.version = "v1-2-gabcdef-dirty";
  const TrialRecord back = record_from_json(record_to_json(r), "test");
  EXPECT_EQ(back.scenario_hash, r.scenario_hash);
  EXPECT_EQ(back.version, r.version);
  EXPECT_EQ(record_to_json(back), record_to_json(r));
}

}  // namespace
}  // namespace coop::trial
