// `coop sweep`: the cross product of --grid axes (and --seeds), one resumable batch per point
// in its own folder; then sweep.csv (one row per point) and one plot per metric against the
// swept value. `coop summarize SWEEP_DIR` re-makes them (the merge step after Slurm).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign.hpp"
#include "cli.hpp"
#include "coop/trial/plots.hpp"
#include "coop/trial/summary.hpp"
#include "coop/trial/trial.hpp"
#include "coop_tool.hpp"

namespace coop::cli {
namespace {

namespace fs = std::filesystem;

struct Point {
  std::string name;                    ///< the point's folder
  std::string label;                   ///< the swept values, for the plots' x axis
  std::vector<std::string> overrides;  ///< key=value of every axis
  std::string seed;                    ///< base seed, or "" for the scenario's
};

struct SweepManifest {
  std::string command, version, scenario;
  std::vector<std::string> keys;
  std::vector<Point> points;
};

// A point's folder: "key=value" parts kept readable; anything but letters, digits and -_.= → _.
std::string folder_name(const std::string& text) {
  std::string out;
  for (char c : text)
    out +=
        std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' || c == '='
            ? c
            : '_';
  return out;
}

std::vector<Point> cross_product(const SweepOptions& o) {
  std::vector<Point> points{Point{}};
  for (const SweepOptions::Axis& axis : o.axes) {
    std::vector<Point> next;
    for (const Point& p : points)
      for (const std::vector<std::string>& values : axis.values) {
        Point q = p;
        std::string text;
        for (std::size_t k = 0; k < axis.keys.size(); ++k) {
          q.overrides.push_back(axis.keys[k] + "=" + values[k]);
          q.name += (q.name.empty() ? "" : "__") + axis.keys[k] + "=" + values[k];
          text += (k ? ":" : "") + values[k];
        }
        q.label += (q.label.empty() ? "" : " / ") + text;
        next.push_back(q);
      }
    points = next;
  }
  std::vector<Point> out;
  for (const Point& p : points) {
    if (o.seeds.empty()) out.push_back(p);
    for (std::uint64_t s : o.seeds) {
      Point q = p;
      q.seed = std::to_string(s);
      q.name += "__seed=" + q.seed;
      out.push_back(q);
    }
  }
  for (Point& p : out) p.name = folder_name(p.name);
  return out;
}

std::string manifest_json(const SweepManifest& m) {
  nlohmann::ordered_json j = {
      {"version", m.version}, {"command", m.command}, {"scenario", m.scenario}, {"keys", m.keys}};
  j["points"] = nlohmann::ordered_json::array();
  for (const Point& p : m.points)
    j["points"].push_back(
        {{"folder", p.name}, {"label", p.label}, {"seed", p.seed}, {"overrides", p.overrides}});
  return manifest_text(j);
}

SweepManifest read_sweep_manifest(const std::string& dir) {
  const fs::path path = fs::path(dir) / "sweep.json";
  try {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open");
    nlohmann::ordered_json n = nlohmann::ordered_json::parse(in);
    SweepManifest m;
    m.command = n.value("command", "");
    m.version = n.value("version", "");
    m.scenario = n.value("scenario", "");
    m.keys = n.value("keys", std::vector<std::string>{});
    for (nlohmann::ordered_json& p : manifest_key(n, "points"))
      m.points.push_back(Point{manifest_key(p, "folder").get<std::string>(), p.value("label", ""),
                               p.value("overrides", std::vector<std::string>{}),
                               p.value("seed", "")});
    return m;
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": bad sweep manifest: " + e.what());
  }
}

BatchOptions point_batch(const SweepOptions& o, const Point& p) {
  BatchOptions b = o.batch;
  for (const std::string& kv : p.overrides) {
    b.common.overrides.push_back(sim::parse_override(kv));
    b.common.override_texts.push_back(kv);
  }
  b.common.seed.reset();
  if (!p.seed.empty()) b.common.seed = std::stoull(p.seed);
  b.common.out_dir = (fs::path(o.batch.common.out_dir) / p.name).string();
  return b;
}

struct MetricColumn {
  const char* key;
  const char* axis;
  trial::Stat trial::MetricStats::*stat;
};
const MetricColumn kMetrics[] = {
    {"completion_time_s", "completion time (s)", &trial::MetricStats::completion_time_s},
    {"angular_displacement_deg", "angular displacement (deg)",
     &trial::MetricStats::angular_displacement_deg},
    {"cumulative_ad_deg", "cumulative AD (deg)", &trial::MetricStats::cumulative_ad_deg},
    {"final_distance_mm", "final distance from goal (mm)", &trial::MetricStats::final_distance_mm},
    {"path_efficiency", "PE", &trial::MetricStats::path_efficiency},
};

// The points' x positions when one key is swept and each of its values is a number (so the
// plot's axis is to scale), else empty: the points are categories in sweep order.
std::vector<double> numeric_axis(const SweepManifest& m, const std::vector<std::string>& labels) {
  if (m.keys.size() != 1) return {};
  std::vector<double> out;
  for (const std::string& label : labels) {
    const auto p = std::find_if(m.points.begin(), m.points.end(),
                                [&](const Point& q) { return q.label == label; });
    if (p == m.points.end() || p->overrides.size() != 1) return {};
    const std::string value = p->overrides.front().substr(p->overrides.front().find('=') + 1);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(v)) return {};
    out.push_back(v);
  }
  return out;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

int summarize_sweep(const std::string& dir) {
  const SweepManifest m = read_sweep_manifest(dir);
  std::ostringstream csv;
  csv << "point";
  for (const std::string& k : m.keys) csv << ',' << k;
  csv << ",seed,trials,successes,timeouts,errors,missing,success_rate";
  for (const MetricColumn& c : kMetrics)
    csv << ',' << c.key << "_mean," << c.key << "_sd," << c.key << "_n";
  csv << '\n';
  // Plot series by seed set; x positions by the points' labels in order of first appearance.
  std::vector<std::string> xs, seeds;
  std::map<std::string, std::map<std::string, trial::ScenarioSummary>> by_seed;
  FolderStatus total;
  PendingPlots pending;  // every point's figures, drawn with the sweep's in one script run
  const trial::PlotTool tool = trial::require_plot_tool();
  for (const Point& p : m.points) {
    const std::string pdir = (fs::path(dir) / p.name).string();
    trial::ScenarioSummary s;
    FolderStatus st;
    if (scan_any_records(pdir)) {
      std::printf("== %s\n", p.name.c_str());
      st = summarize_dir(pdir, {}, &pending);
      std::vector<trial::TrialRecord> recs;
      const auto manifest = read_manifest(pdir);
      if (manifest && !manifest->scenarios.empty())
        for (const auto& [k, r] : scan_records(pdir, manifest->scenarios.front().label))
          recs.push_back(r);
      const auto sums = trial::summarise(recs);
      if (!sums.empty()) s = sums.front();
    } else {
      const auto manifest = read_manifest(pdir);
      st.expected = st.missing =
          manifest && !manifest->scenarios.empty() ? manifest->scenarios.front().trials : 0;
    }
    total.expected += st.expected;
    total.successes += st.successes;
    total.timeouts += st.timeouts;
    total.errors += st.errors;
    total.missing += st.missing;
    csv << p.name;
    for (const std::string& kv : p.overrides) csv << ',' << kv.substr(kv.find('=') + 1);
    csv << ',' << p.seed << ',' << s.trials << ',' << s.successes << ',' << s.timeouts << ','
        << s.errors << ',' << st.missing << ',' << num(trial::success_rate(s));
    for (const MetricColumn& c : kMetrics) {
      const trial::Stat& v = s.observer.*(c.stat);
      csv << ',' << num(v.mean) << ',' << num(v.sd) << ',' << v.n;
    }
    csv << '\n';
    if (std::find(xs.begin(), xs.end(), p.label) == xs.end()) xs.push_back(p.label);
    const std::string seed = p.seed.empty() ? "scenario seed" : "seed " + p.seed;
    if (std::find(seeds.begin(), seeds.end(), seed) == seeds.end()) seeds.push_back(seed);
    by_seed[seed][p.label] = s;
  }
  trial::write_file_atomic((fs::path(dir) / "sweep.csv").string(), csv.str());
  fs::create_directories(fs::path(dir) / "plots");
  std::string x_label;
  for (const std::string& k : m.keys) x_label += (x_label.empty() ? "" : " / ") + k;
  auto series_of = [&](auto value, auto spread) {
    std::vector<trial::SweepSeries> out;
    for (const std::string& seed : seeds) {
      trial::SweepSeries ser{seed, {}, {}, {}};
      for (const std::string& x : xs) {
        const auto it = by_seed[seed].find(x);
        const bool have = it != by_seed[seed].end() && it->second.trials > 0;
        ser.mean.push_back(have ? value(it->second) : trial::kNaN);
        ser.sd.push_back(have ? spread(it->second) : trial::kNaN);
        ser.success_rate.push_back(have ? trial::success_rate(it->second) : trial::kNaN);
      }
      out.push_back(ser);
    }
    return out;
  };
  const std::vector<double> x_values = numeric_axis(m, xs);
  const std::string label = trial::safe_file_name(fs::path(m.scenario).stem().string());
  std::vector<trial::SweepFigure> figures;
  for (const MetricColumn& c : kMetrics)
    figures.push_back(
        {c.key, label + ": " + c.axis, x_label, c.axis, xs, x_values,
         series_of([&](const trial::ScenarioSummary& s) { return (s.observer.*(c.stat)).mean; },
                   [&](const trial::ScenarioSummary& s) { return (s.observer.*(c.stat)).sd; })});
  figures.push_back(
      {"success_rate", label + ": success rate", x_label, "success rate (%)", xs, x_values,
       series_of([](const trial::ScenarioSummary& s) { return 100.0 * trial::success_rate(s); },
                 [](const trial::ScenarioSummary&) { return trial::kNaN; })});
  const std::vector<std::string> plots =
      trial::write_sweep_plot_data(figures, (fs::path(dir) / "plots").string());
  pending.plots_dirs.push_back((fs::path(dir) / "plots").string());
  pending.figures.insert(pending.figures.end(), plots.begin(), plots.end());
  trial::draw_plots(tool, pending.plots_dirs, pending.figures);
  for (const std::string& point : pending.reports) write_report(point);
  const std::string report = write_report(dir);
  std::printf("\nwrote %s/sweep.csv (%zu points), %zu plots in %s/plots and %s\n", dir.c_str(),
              m.points.size(), plots.size(), dir.c_str(), report.c_str());
  return total.exit_code();
}

int cmd_sweep(const SweepOptions& o, const std::string& exe) {
  if (!o.batch.slurm.enabled) hold_stop_signals();
  trial::require_plot_tool();  // a missing matplotlib stops the sweep before any trial runs
  const std::vector<Point> points = cross_product(o);
  SweepManifest m{
      shell_command(g_command_line), COOP_VERSION, o.batch.common.scenarios.front(), {}, points};
  for (const SweepOptions::Axis& a : o.axes)
    m.keys.insert(m.keys.end(), a.keys.begin(), a.keys.end());
  // Plan every point first: a bad value or a refused resume stops the sweep before it runs.
  std::vector<std::pair<BatchOptions, BatchPlan>> batches;
  for (const Point& p : points) {
    BatchOptions b = point_batch(o, p);
    BatchPlan plan = plan_batch(b);
    batches.emplace_back(std::move(b), std::move(plan));
  }
  if (o.batch.slurm.dry_run)
    return submit_slurm(batches, o.batch.slurm, exe, o.batch.common.out_dir);
  fs::create_directories(o.batch.common.out_dir);
  trial::write_file_atomic((fs::path(o.batch.common.out_dir) / "sweep.json").string(),
                           manifest_json(m));
  for (const auto& [b, plan] : batches) write_manifest(b.common.out_dir, plan.manifest);
  if (o.batch.slurm.enabled)
    return submit_slurm(batches, o.batch.slurm, exe, o.batch.common.out_dir);
  for (std::size_t i = 0; i < batches.size(); ++i) {
    const auto& [b, plan] = batches[i];
    std::fprintf(stderr, "coop: sweep point %zu/%zu: %s (%zu trials to run)\n", i + 1,
                 batches.size(), points[i].name.c_str(), plan.jobs.size());
    if (const int sig = run_local(plan, b, exe)) {
      std::fprintf(stderr, "coop: interrupted (%s) at point %s; run the same command to resume\n",
                   strsignal(sig), points[i].name.c_str());
      summarize_sweep(o.batch.common.out_dir);
      return tool::kExitInterrupted;
    }
  }
  return summarize_sweep(o.batch.common.out_dir);
}

}  // namespace coop::cli
