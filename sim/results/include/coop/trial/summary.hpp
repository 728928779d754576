// The batch summary: mean and SD of the thesis's metrics per scenario (Table I/II layout),
// success rate, behaviour time shares; as Markdown and CSV.
#pragma once

#include <string>
#include <vector>

#include "coop/trial/record.hpp"

namespace coop::trial {

/// Mean and sample SD (n − 1) of the finite values; n counts them. NaN when n == 0 (SD: n < 2).
struct Stat {
  int n = 0;
  double mean = kNaN;
  double sd = kNaN;
};

struct MetricStats {
  Stat completion_time_s, angular_displacement_deg, cumulative_ad_deg, final_distance_mm,
      path_efficiency;
};

struct ScenarioSummary {
  std::string scenario;
  std::string scenario_file;
  int trials = 0;
  int successes = 0;
  int timeouts = 0;
  int errors = 0;
  /// Over successful trials (the thesis reports completed trials).
  MetricStats observer, truth;
  /// Mean share of robot-time per behaviour over all non-error trials, indexed by BehaviorState.
  std::array<double, kBehaviorStateCount> time_share{};
  double transitions_mean = kNaN;
  double wall_time_mean_s = kNaN;
  double sim_time_mean_s = kNaN;
  /// Over all non-error trials: frames with both markers valid (fraction), the longest stretch
  /// without them (s), and how far the box moved (m) and turned (deg), start to end.
  Stat markers_valid, longest_invalid_s, box_moved_m, box_turned_deg;
  double worst_markers_valid = kNaN;  ///< the lowest fraction of any trial
  double worst_longest_invalid_s = kNaN;
};

/// `v` with `decimals` decimals, "–" when it is not finite (the tables' number format).
std::string format_fixed(double v, int decimals);

/// The success rate: successes over trials that ran to a verdict (errors are a broken run, not a
/// failure of the method, so they count neither way). NaN when none did.
double success_rate(const ScenarioSummary& summary);

/// The thesis's published Table I (Experiment A) or Table II (Experiment B) (docs/calibration.md),
/// for the scenarios labelled exp_a and exp_b; nullptr for every other scenario.
struct ThesisTable {
  const char* name;  ///< "Table I" / "Table II"
  MetricSet mean, sd;
};
const ThesisTable* thesis_table(const std::string& scenario_label);
/// The calibration bar (docs/calibration.md): the simulated mean of `metric` lies within one
/// thesis SD of the thesis's mean, or for PE within 0.03.
bool meets_thesis_bar(const ThesisTable& table, double MetricSet::*metric, double simulated_mean);

/// Groups records by scenario (in order of first appearance) and summarises each.
std::vector<ScenarioSummary> summarise(const std::vector<TrialRecord>& records);

/// The Markdown summary (thesis layout: rows "mean" and "SD" per experiment; columns
/// completion time, AD, CAD, final distance, PE), with the ground-truth table and time shares.
std::string summary_markdown(const std::vector<ScenarioSummary>& summaries,
                             const std::string& title);

/// One row per scenario, source (observer | truth) and metric: mean, sd, n; plus success rate.
std::string summary_csv(const std::vector<ScenarioSummary>& summaries);

}  // namespace coop::trial
