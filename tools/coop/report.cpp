// report.html: one self-contained page per results folder (inline CSS, pictures by relative
// path, nothing fetched from the network): the summary in the thesis's layout with its Tables I
// and II beside Experiments A and B, success rates, plots with a per-trial legend, time-lapses,
// a per-trial table linking each trial's files, the scenario files, the command and the version.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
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

const char kStyle[] = R"(<style>
body{font-family:sans-serif;margin:24px;color:#222;max-width:1400px}
h1{font-size:1.6em}h2{margin-top:1.6em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #bbb;padding:3px 7px;font-size:.9em}
th{background:#eee}td.n{text-align:right}tr.thesis td{background:#f4f0e6}
.ok{color:#070}.bad{color:#b00}.swatch{display:inline-block;width:14px;height:14px;border:1px solid #444}
img{max-width:100%;border:1px solid #ddd;margin:4px}figure{display:inline-block;margin:6px;max-width:48%}
pre{background:#f6f6f6;padding:8px;overflow-x:auto;font-size:.85em}code{background:#f3f3f3}
</style>)";

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string fmt(double v, int decimals) {
  return trial::format_fixed(v, decimals);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Metric {
  const char* header;
  double trial::MetricSet::*field;
  trial::Stat trial::MetricStats::*stat;
  int decimals;
};
const Metric kMetrics[] = {
    {"completion time (s)", &trial::MetricSet::completion_time_s,
     &trial::MetricStats::completion_time_s, 2},
    {"angular displacement (deg)", &trial::MetricSet::angular_displacement_deg,
     &trial::MetricStats::angular_displacement_deg, 2},
    {"cumulative AD (deg)", &trial::MetricSet::cumulative_ad_deg,
     &trial::MetricStats::cumulative_ad_deg, 2},
    {"final distance from goal (mm)", &trial::MetricSet::final_distance_mm,
     &trial::MetricStats::final_distance_mm, 1},
    {"PE", &trial::MetricSet::path_efficiency, &trial::MetricStats::path_efficiency, 4},
};

void metric_header(std::ostringstream& o, const char* first) {
  o << "<tr><th>" << first << "</th>";
  for (const Metric& m : kMetrics) o << "<th>" << m.header << "</th>";
  o << "</tr>\n";
}

// The thesis's layout: mean and SD rows per experiment; its published table beside A and B.
void summary_tables(std::ostringstream& o, const std::vector<trial::ScenarioSummary>& sums) {
  o << "<h2>Results (thesis layout)</h2>\n<p>Mean and SD over the successful trials, from the "
       "Observer's frames (PE and angles in image pixels, final distance via the floor "
       "calibration). For Experiments A and B the thesis's published Table I and Table II are "
       "shown beside the simulated figures; ✓ marks a simulated mean within one thesis SD "
       "(PE: within 0.03).</p>\n"
       "<table id=\"summary\">\n";
  metric_header(o, "");
  for (const trial::ScenarioSummary& s : sums) {
    const trial::MetricStats& m = s.observer;
    o << "<tr><td>" << esc(s.scenario) << " mean (" << m.completion_time_s.n << " trials)</td>";
    const trial::ThesisTable* t = trial::thesis_table(s.scenario);
    for (const Metric& c : kMetrics) {
      const double v = (m.*(c.stat)).mean;
      o << "<td class=n>" << fmt(v, c.decimals);
      if (t && std::isfinite(v))
        o << (trial::meets_thesis_bar(*t, c.field, v) ? " <span class=ok>✓</span>"
                                                      : " <span class=bad>✗</span>");
      o << "</td>";
    }
    o << "</tr>\n<tr><td>" << esc(s.scenario) << " SD</td>";
    for (const Metric& c : kMetrics)
      o << "<td class=n>" << fmt((m.*(c.stat)).sd, c.decimals) << "</td>";
    o << "</tr>\n";
    if (!t) continue;
    o << "<tr class=thesis><td>thesis " << t->name << " mean (real robots)</td>";
    for (const Metric& c : kMetrics)
      o << "<td class=n>" << fmt(t->mean.*(c.field), c.decimals) << "</td>";
    o << "</tr>\n<tr class=thesis><td>thesis " << t->name << " SD</td>";
    for (const Metric& c : kMetrics)
      o << "<td class=n>" << fmt(t->sd.*(c.field), c.decimals) << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
  o << "<h2>Success</h2>\n<p>The success rate leaves out trials that ended in an error.</p>\n"
       "<table id=\"success\"><tr><th>scenario</th><th>trials</th><th>success</th><th>timeout</th>"
       "<th>error</th><th>success rate</th><th>mean simulated time (s)</th></tr>\n";
  for (const trial::ScenarioSummary& s : sums)
    o << "<tr><td>" << esc(s.scenario) << "</td><td class=n>" << s.trials << "</td><td class=n>"
      << s.successes << "</td><td class=n>" << s.timeouts << "</td><td class=n>" << s.errors
      << "</td><td class=n>" << fmt(100.0 * trial::success_rate(s), 1) << " %</td><td class=n>"
      << fmt(s.sim_time_mean_s, 1) << "</td></tr>\n";
  o << "</table>\n";
}

std::string link_if(const fs::path& dir, const std::string& rel, const std::string& text) {
  return fs::exists(dir / rel) ? "<a href=\"" + esc(rel) + "\">" + text + "</a>" : "";
}

void figures(std::ostringstream& o, const fs::path& dir, const std::string& filter,
             const std::string& heading) {
  std::vector<std::string> pics;
  if (fs::is_directory(dir / "plots"))
    for (const fs::directory_entry& f : fs::directory_iterator(dir / "plots")) {
      const std::string name = f.path().filename().string();
      if (f.path().extension() == ".png" && name.find(filter) != std::string::npos)
        pics.push_back(name);
    }
  std::sort(pics.begin(), pics.end());
  if (pics.empty()) return;
  o << "<h2>" << heading << "</h2>\n";
  // The PNG on the page; it links to the vector version (SVG) where there is one.
  for (const std::string& p : pics) {
    const std::string svg = fs::path(p).replace_extension(".svg").string();
    const bool vector = fs::exists(dir / "plots" / svg);
    o << "<figure><a href=\"plots/" << esc(vector ? svg : p) << "\"><img src=\"plots/" << esc(p)
      << "\" alt=\"" << esc(p) << "\"></a><figcaption>" << esc(p)
      << (vector ? " (click for SVG)" : "") << "</figcaption></figure>\n";
  }
}

// One row per trial; the swatch is the trial's colour in that scenario's path plots.
void trial_table(std::ostringstream& o, const fs::path& dir,
                 const std::vector<trial::TrialRecord>& recs) {
  std::map<std::string, std::size_t> drawn;  // non-error trials per scenario
  for (const trial::TrialRecord& r : recs)
    if (r.outcome != trial::Outcome::kError) ++drawn[r.scenario];
  std::map<std::string, std::size_t> index;
  o << "<h2>Trials</h2>\n<p>The colour is the trial's line in its scenario's path plots.</p>\n"
       "<table id=\"trials\"><tr><th>colour</th><th>scenario</th><th>trial</th><th>seed</th>"
       "<th>outcome</th><th>stop reason</th>";
  for (const Metric& m : kMetrics) o << "<th>" << m.header << "</th>";
  o << "<th>files</th></tr>\n";
  for (const trial::TrialRecord& r : recs) {
    std::string swatch;
    if (r.outcome != trial::Outcome::kError) {
      const cv::Scalar c = trial::trial_colour(index[r.scenario]++, drawn[r.scenario]);
      char css[64];
      std::snprintf(css, sizeof css, "rgb(%d,%d,%d)", static_cast<int>(c[2]),
                    static_cast<int>(c[1]), static_cast<int>(c[0]));
      swatch = std::string("<span class=swatch style=\"background:") + css + "\"></span>";
    }
    const std::string stem =
        "trials/" + trial::safe_file_name(r.scenario) + "/trial_" + std::to_string(r.trial);
    const std::string media =
        "plots/" + trial::safe_file_name(r.scenario) + "_trial_" + std::to_string(r.trial);
    const char* cls = r.outcome == trial::Outcome::kSuccess ? "ok" : "bad";
    o << "<tr><td>" << swatch << "</td><td>" << esc(r.scenario) << "</td><td class=n>" << r.trial
      << "</td><td class=n>" << r.seed << "</td><td class=" << cls << ">"
      << trial::to_string(r.outcome) << "</td><td>" << esc(r.stop_reason) << "</td>";
    for (const Metric& m : kMetrics)
      o << "<td class=n>" << fmt(r.observer.*(m.field), m.decimals) << "</td>";
    std::string files;
    for (const auto& [rel, text] : {std::pair<std::string, std::string>{stem + ".json", "record"},
                                    {stem + "_trace.csv", "trace"},
                                    {stem + "_transitions.csv", "transitions"},
                                    {stem + ".log", "log"},
                                    {media + "_video.avi", "video"},
                                    {media + "_timelapse.png", "time-lapse"}}) {
      const std::string l = link_if(dir, rel, text);
      if (!l.empty()) files += (files.empty() ? "" : " · ") + l;
    }
    o << "<td>" << files << "</td></tr>\n";
  }
  o << "</table>\n";
}

void provenance(std::ostringstream& o, const std::string& version, const std::string& command) {
  o << "<h2>How this was made</h2>\n<table id=\"provenance\"><tr><th>command</th><td><code>"
    << esc(command.empty() ? "(not recorded)" : command) << "</code></td></tr>\n"
    << "<tr><th>software version</th><td><code>" << esc(version)
    << "</code> (git describe at "
       "build time)</td></tr>\n"
    << "<tr><th>report written by</th><td><code>" << esc(tool::version_line("coop"))
    << "</code></td></tr></table>\n";
}

void scenario_files(std::ostringstream& o, const fs::path& dir) {
  const fs::path root = dir / "scenarios";
  if (!fs::is_directory(root)) return;
  o << "<h2>Scenario files</h2>\n<p>As they were when the trials ran (each scenario and the "
       "files it extends).</p>\n";
  std::vector<fs::path> folders;
  for (const fs::directory_entry& d : fs::directory_iterator(root))
    if (d.is_directory()) folders.push_back(d.path());
  std::sort(folders.begin(), folders.end());
  for (const fs::path& f : folders) {
    std::vector<fs::path> files;
    for (const fs::directory_entry& y : fs::directory_iterator(f)) files.push_back(y.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& y : files)
      o << "<details><summary>" << esc(f.filename().string() + "/" + y.filename().string())
        << "</summary><pre>" << esc(read_text(y)) << "</pre></details>\n";
  }
}

std::string page_head(const std::string& title) {
  std::time_t t = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + esc(title) +
         "</title>\n" + kStyle + "</head><body>\n<h1>" + esc(title) + "</h1>\n<p>Written " + when +
         ".</p>\n";
}

std::string batch_report(const fs::path& dir) {
  const std::vector<trial::TrialRecord> recs =
      trial::read_records_jsonl((dir / "records.jsonl").string());
  const auto manifest = read_manifest(dir.string());
  std::ostringstream o;
  o << page_head("coop results: " + dir.filename().string());
  summary_tables(o, trial::summarise(recs));
  const std::string summary = read_text(dir / "summary.md");
  const std::size_t missing = summary.find("## Missing and errored trials");
  if (missing != std::string::npos) {
    o << "<h2>Missing and errored trials</h2>\n<pre>";
    const std::size_t end = summary.find("\n## ", missing + 4);
    o << esc(summary.substr(missing + 31,
                            end == std::string::npos ? std::string::npos : end - missing - 31))
      << "</pre>\n";
  }
  figures(o, dir, "_paths.png", "Paths");
  figures(o, dir, "_hist.png", "Final distance from goal");
  figures(o, dir, "_timelapse.png", "Time-lapses");
  trial_table(o, dir, recs);
  o << "<p>Also: <a href=\"summary.md\">summary.md</a> · <a href=\"summary.csv\">summary.csv</a> · "
       "<a href=\"records.csv\">records.csv</a> · <a "
       "href=\"records.jsonl\">records.jsonl</a></p>\n";
  scenario_files(o, dir);
  provenance(o, manifest ? manifest->version : (recs.empty() ? "" : recs.front().version),
             manifest ? manifest->command : "");
  o << "</body></html>\n";
  return o.str();
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read_text(p));
  std::string line;
  while (std::getline(in, line)) {
    rows.emplace_back(1);
    for (char c : line) {
      if (c == ',')
        rows.back().emplace_back();
      else
        rows.back().back() += c;
    }
  }
  return rows;
}

std::string sweep_report(const fs::path& dir) {
  std::ostringstream o;
  o << page_head("coop sweep: " + dir.filename().string());
  const auto rows = read_csv(dir / "sweep.csv");
  o << "<h2>Points</h2>\n<p>One row per point: trial counts, success rate and mean / SD / n of "
       "each metric over the successful trials (Observer). The point's name links to its own "
       "report. Also as <a href=\"sweep.csv\">sweep.csv</a>.</p>\n<table id=\"sweep\">\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    o << "<tr>";
    for (std::size_t k = 0; k < rows[i].size(); ++k) {
      const std::string& cell = rows[i][k];
      if (i == 0)
        o << "<th>" << esc(cell) << "</th>";
      else if (k == 0)
        o << "<td>" << link_if(dir, cell + "/report.html", esc(cell))
          << (fs::exists(dir / cell / "report.html") ? "" : esc(cell)) << "</td>";
      else
        o << "<td class=n>" << esc(cell) << "</td>";
    }
    o << "</tr>\n";
  }
  o << "</table>\n";
  figures(o, dir, "sweep_", "Metrics against the swept value");
  // The scenario files of the first point that has them (the points differ only by --set).
  for (size_t i = 1; i < rows.size(); ++i)
    if (fs::is_directory(dir / rows[i][0] / "scenarios")) {
      scenario_files(o, dir / rows[i][0]);
      break;
    }
  const auto m = read_text(dir / "sweep.json");
  const auto manifest = read_manifest((dir / (rows.size() > 1 ? rows[1][0] : "")).string());
  o << "<h2>Sweep manifest</h2>\n<pre>" << esc(m) << "</pre>\n";
  provenance(o, manifest ? manifest->version : "", manifest ? manifest->command : "");
  o << "</body></html>\n";
  return o.str();
}

}  // namespace

std::string write_report(const std::string& dir_text) {
  const fs::path dir(dir_text);
  const bool sweep = fs::exists(dir / "sweep.json");
  if (!sweep && !fs::exists(dir / "records.jsonl"))
    throw InputError(dir_text + ": no records.jsonl (run `coop summarize " + dir_text + "` first)");
  const std::string path = (dir / "report.html").string();
  trial::write_file_atomic(path, sweep ? sweep_report(dir) : batch_report(dir));
  return path;
}

}  // namespace coop::cli
