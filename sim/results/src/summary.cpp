#include "coop/trial/summary.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>

#include "coop/trial/stats.hpp"

namespace coop::trial {
namespace {

using Field = double MetricSet::*;

struct Column {
  const char* header;
  const char* key;
  Field field;
  Stat MetricStats::*stat;
  int decimals;
};

const Column kColumns[] = {
    {"completion time (s)", "completion_time_s", &MetricSet::completion_time_s,
     &MetricStats::completion_time_s, 2},
    {"angular displacement (deg)", "angular_displacement_deg", &MetricSet::angular_displacement_deg,
     &MetricStats::angular_displacement_deg, 2},
    {"cumulative AD (deg)", "cumulative_ad_deg", &MetricSet::cumulative_ad_deg,
     &MetricStats::cumulative_ad_deg, 2},
    {"final distance from goal (mm)", "final_distance_mm", &MetricSet::final_distance_mm,
     &MetricStats::final_distance_mm, 2},
    {"PE", "path_efficiency", &MetricSet::path_efficiency, &MetricStats::path_efficiency, 4},
};

MetricStats stats_of(const std::vector<const TrialRecord*>& recs, MetricSet TrialRecord::*source) {
  MetricStats out;
  for (const Column& c : kColumns) {
    std::vector<double> values;
    for (const TrialRecord* r : recs) values.push_back((r->*source).*(c.field));
    out.*(c.stat) = stat_of(values);
  }
  return out;
}

std::string fmt(double v, int decimals) {
  return format_fixed(v, decimals);
}

void metric_table(std::ostringstream& o, const std::vector<ScenarioSummary>& sums,
                  MetricStats ScenarioSummary::*src) {
  o << "| |";
  for (const Column& c : kColumns) o << ' ' << c.header << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < std::size(kColumns); ++i) o << "---|";
  o << '\n';
  for (const ScenarioSummary& s : sums) {
    const MetricStats& m = s.*src;
    o << "| " << s.scenario << " mean (" << (m.completion_time_s.n) << " trials) |";
    for (const Column& c : kColumns) o << ' ' << fmt((m.*(c.stat)).mean, c.decimals) << " |";
    o << "\n| " << s.scenario << " SD |";
    for (const Column& c : kColumns) o << ' ' << fmt((m.*(c.stat)).sd, c.decimals) << " |";
    o << '\n';
  }
}

/// The highest (or lowest) finite value; NaN if there is none (records from before the field).
double finite_extreme(const std::vector<double>& values, bool highest) {
  double out = kNaN;
  for (double v : values)
    if (std::isfinite(v) && (std::isnan(out) || (highest ? v > out : v < out))) out = v;
  return out;
}

void observer_and_box(const std::vector<const TrialRecord*>& ran, ScenarioSummary& s) {
  std::vector<double> valid, longest, moved, turned;
  for (const TrialRecord* r : ran) {
    valid.push_back(r->markers_valid_fraction);
    longest.push_back(r->longest_markers_invalid_s);
    moved.push_back(r->box_moved_m);
    turned.push_back(r->box_turned_deg);
  }
  s.worst_markers_valid = finite_extreme(valid, false);
  s.worst_longest_invalid_s = finite_extreme(longest, true);
  s.markers_valid = stat_of(valid);
  s.longest_invalid_s = stat_of(longest);
  s.box_moved_m = stat_of(moved);
  s.box_turned_deg = stat_of(turned);
}

std::string mean_sd(const Stat& st, double scale, int decimals) {
  return fmt(st.mean * scale, decimals) + " ± " + fmt(st.sd * scale, decimals);
}

const ThesisTable kTableI{
    "Table I", {167.14, 0.9595, 15.74, 105.69, 154.14}, {67.41, 0.0554, 12.35, 101.19, 157.84}};
const ThesisTable kTableII{
    "Table II", {141.57, 0.9646, 32.68, 174.47, 369.96}, {48.00, 0.0216, 7.58, 43.72, 151.65}};

// Simulated beside published: the thesis's mean and SD, and whether the simulated mean meets the
// calibration bar (✓/✗).
void thesis_section(std::ostringstream& o, const std::vector<ScenarioSummary>& sums) {
  bool any = false;
  for (const ScenarioSummary& s : sums) {
    const ThesisTable* t = thesis_table(s.scenario);
    if (!t) continue;
    if (!any) {
      o << "\n## Against the thesis\n\nThe thesis's published tables beside the simulated "
           "figures above; ✓ when the simulated mean is within one thesis SD (PE: within 0.03, the "
           "calibration bar).\n\n| |";
      for (const Column& c : kColumns) o << ' ' << c.header << " |";
      o << "\n|---|";
      for (std::size_t i = 0; i < std::size(kColumns); ++i) o << "---|";
      o << '\n';
      any = true;
    }
    o << "| " << s.scenario << " thesis " << t->name << " mean |";
    for (const Column& c : kColumns) o << ' ' << fmt(t->mean.*(c.field), c.decimals) << " |";
    o << "\n| " << s.scenario << " thesis " << t->name << " SD |";
    for (const Column& c : kColumns) o << ' ' << fmt(t->sd.*(c.field), c.decimals) << " |";
    o << "\n| " << s.scenario << " simulated mean |";
    for (const Column& c : kColumns) {
      const double v = (s.observer.*(c.stat)).mean;
      const bool ok = meets_thesis_bar(*t, c.field, v);
      o << ' ' << fmt(v, c.decimals) << (std::isfinite(v) ? (ok ? " ✓" : " ✗") : "") << " |";
    }
    o << '\n';
  }
}

}  // namespace

std::string format_fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

double success_rate(const ScenarioSummary& s) {
  const int ran = s.trials - s.errors;
  return ran > 0 ? static_cast<double>(s.successes) / ran : kNaN;
}

const ThesisTable* thesis_table(const std::string& label) {
  if (label == "exp_a") return &kTableI;
  if (label == "exp_b") return &kTableII;
  return nullptr;
}

bool meets_thesis_bar(const ThesisTable& table, double MetricSet::*metric, double simulated_mean) {
  const double tolerance = metric == &MetricSet::path_efficiency ? 0.03 : table.sd.*metric;
  return std::abs(simulated_mean - table.mean.*metric) <= tolerance;
}

std::vector<ScenarioSummary> summarise(const std::vector<TrialRecord>& records) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const TrialRecord*>> groups;
  for (const TrialRecord& r : records) {
    if (!groups.count(r.scenario)) order.push_back(r.scenario);
    groups[r.scenario].push_back(&r);
  }
  std::vector<ScenarioSummary> out;
  for (const std::string& name : order) {
    const std::vector<const TrialRecord*>& all = groups[name];
    ScenarioSummary s;
    s.scenario = name;
    s.scenario_file = all.front()->scenario_file;
    s.trials = static_cast<int>(all.size());
    std::vector<const TrialRecord*> ok, ran;
    std::vector<double> transitions, wall, simt;
    for (const TrialRecord* r : all) {
      if (r->outcome == Outcome::kSuccess) ++s.successes, ok.push_back(r);
      if (r->outcome == Outcome::kTimeout) ++s.timeouts;
      if (r->outcome == Outcome::kError) ++s.errors;
      if (r->outcome != Outcome::kError) {
        ran.push_back(r);
        transitions.push_back(r->transitions_total);
        wall.push_back(r->wall_time_s);
        simt.push_back(r->sim_time_s);
      }
    }
    s.observer = stats_of(ok, &TrialRecord::observer);
    s.truth = stats_of(ok, &TrialRecord::truth);
    for (int i = 0; i < kBehaviorStateCount; ++i) {
      std::vector<double> shares;
      for (const TrialRecord* r : ran) shares.push_back(r->time_share[static_cast<std::size_t>(i)]);
      const Stat st = stat_of(shares);
      s.time_share[static_cast<std::size_t>(i)] = st.n ? st.mean : 0.0;
    }
    observer_and_box(ran, s);
    s.transitions_mean = stat_of(transitions).mean;
    s.wall_time_mean_s = stat_of(wall).mean;
    s.sim_time_mean_s = stat_of(simt).mean;
    out.push_back(s);
  }
  return out;
}

std::string summary_markdown(const std::vector<ScenarioSummary>& sums, const std::string& title) {
  std::ostringstream o;
  o << "# " << title << "\n\n";
  o << "Metrics over the successful trials, from the Observer's frames (PE and angles in image "
       "pixels, "
       "final distance via the floor calibration), in the layout of the thesis's Tables I and "
       "II.\n\n";
  metric_table(o, sums, &ScenarioSummary::observer);
  thesis_section(o, sums);
  o << "\n## Success\n\nThe success rate leaves out trials that ended in an error (a crashed "
       "run says nothing about the method).\n\n| scenario | trials | success | timeout | error | "
       "success rate | mean sim time (s) | mean wall time (s) "
       "|\n|---|---|---|---|---|---|---|---|\n";
  for (const ScenarioSummary& s : sums)
    o << "| " << s.scenario << " | " << s.trials << " | " << s.successes << " | " << s.timeouts
      << " | " << s.errors << " | " << fmt(100.0 * success_rate(s), 1) << " % | "
      << fmt(s.sim_time_mean_s, 1) << " | " << fmt(s.wall_time_mean_s, 2) << " |\n";
  o << "\n## Ground truth\n\nThe same metrics from the physics (box pose, marker centres on the "
       "floor), so the "
       "Observer's error is visible.\n\n";
  metric_table(o, sums, &ScenarioSummary::truth);
  o << "\n## Time per behaviour\n\nShare of robot-time in each behaviour (%, mean over trials that "
       "ran), and "
       "transitions per trial.\n\n| scenario |";
  for (int i = 0; i < kBehaviorStateCount; ++i)
    o << ' ' << coop::to_string(static_cast<BehaviorState>(i)) << " |";
  o << " transitions |\n|---|";
  for (int i = 0; i <= kBehaviorStateCount; ++i) o << "---|";
  o << '\n';
  for (const ScenarioSummary& s : sums) {
    o << "| " << s.scenario << " |";
    for (double v : s.time_share) o << ' ' << fmt(100.0 * v, 1) << " |";
    o << ' ' << fmt(s.transitions_mean, 1) << " |\n";
  }
  o << "\n## Observer and box\n\nPer trial (mean ± SD over trials that ran, and the worst "
       "trial): frames in which the Observer saw both box markers, the longest stretch without "
       "them, and how far the box moved and turned from start to end (ground truth).\n\n"
       "| scenario | both markers valid (% of frames) | worst trial (%) | longest invalid "
       "stretch (s) | worst trial (s) | box moved (m) | box turned (deg) |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const ScenarioSummary& s : sums)
    o << "| " << s.scenario << " | " << mean_sd(s.markers_valid, 100.0, 1) << " | "
      << fmt(100.0 * s.worst_markers_valid, 1) << " | " << mean_sd(s.longest_invalid_s, 1.0, 1)
      << " | " << fmt(s.worst_longest_invalid_s, 1) << " | " << mean_sd(s.box_moved_m, 1.0, 2)
      << " | " << mean_sd(s.box_turned_deg, 1.0, 1) << " |\n";
  return o.str();
}

std::string summary_csv(const std::vector<ScenarioSummary>& sums) {
  std::ostringstream o;
  o << "scenario,trials,successes,success_rate,source,metric,n,mean,sd\n";
  char buf[64];
  auto num = [&](double v) -> std::string {
    if (!std::isfinite(v)) return "";
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
  };
  for (const ScenarioSummary& s : sums)
    for (const auto& [source, stats] :
         {std::pair<const char*, const MetricStats*>{"observer", &s.observer},
          std::pair<const char*, const MetricStats*>{"truth", &s.truth}})
      for (const Column& c : kColumns) {
        const Stat& st = (*stats).*(c.stat);
        o << s.scenario << ',' << s.trials << ',' << s.successes << ',' << num(success_rate(s))
          << ',' << source << ',' << c.key << ',' << st.n << ',' << num(st.mean) << ','
          << num(st.sd) << '\n';
      }
  // Per-trial quantities over every trial that ran, not only the successes.
  for (const ScenarioSummary& s : sums)
    for (const auto& [key, st] :
         {std::pair<const char*, const Stat*>{"markers_valid_fraction", &s.markers_valid},
          {"longest_markers_invalid_s", &s.longest_invalid_s},
          {"box_moved_m", &s.box_moved_m},
          {"box_turned_deg", &s.box_turned_deg}})
      o << s.scenario << ',' << s.trials << ',' << s.successes << ',' << num(success_rate(s))
        << ",trial," << key << ',' << st->n << ',' << num(st->mean) << ',' << num(st->sd) << '\n';
  return o.str();
}

}  // namespace coop::trial
