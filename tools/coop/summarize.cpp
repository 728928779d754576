// `coop summarize`: gathers a results folder's per-trial records and traces into the merged
// records, the summary tables, the plots and report.html, and says which trials are missing or
// ended in an error.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "campaign.hpp"
#include "cli.hpp"
#include "coop/trial/plots.hpp"
#include "coop/trial/summary.hpp"
#include "coop/trial/trial.hpp"
#include "coop_tool.hpp"

namespace coop::cli {

namespace fs = std::filesystem;

namespace {

std::vector<trial::PlotTrial> read_trials(const fs::path& trials_dir) {
  std::vector<trial::PlotTrial> trials;
  for (const fs::directory_entry& scen : fs::directory_iterator(trials_dir)) {
    if (!scen.is_directory()) continue;
    for (const fs::directory_entry& f : fs::directory_iterator(scen.path())) {
      const std::string name = f.path().filename().string();
      if (f.path().extension() != ".json" || name.rfind("trial_", 0) != 0) continue;
      std::vector<trial::TrialRecord> records;
      try {
        records = trial::read_records_jsonl(f.path().string());
      } catch (const std::runtime_error& e) {
        throw InputError(e.what());
      }
      for (trial::TrialRecord& r : records) {
        trial::PlotTrial t{r, {}};
        const fs::path trace = f.path().parent_path() / (f.path().stem().string() + "_trace.csv");
        if (r.outcome != trial::Outcome::kError && fs::exists(trace))
          t.trace = trial::read_trace_csv(trace.string());
        trials.push_back(std::move(t));
      }
    }
  }
  return trials;
}

// Trials the manifest expects that have no record, and trials that ended in an error, as a
// Markdown section ("" when there are none); counts go into `status`.
std::string missing_and_errors(const std::string& dir, const std::vector<trial::TrialRecord>& recs,
                               FolderStatus& status) {
  std::map<std::string, int> expected;  // label → trials
  if (const auto m = read_manifest(dir))
    for (const ManifestScenario& s : m->scenarios) expected[s.label] = s.trials;
  std::map<std::string, std::set<int>> have;
  for (const trial::TrialRecord& r : recs) {
    have[r.scenario].insert(r.trial);
    // Without a manifest (a folder of `coop run`s), gaps below the highest index are missing.
    if (!expected.count(r.scenario) || expected[r.scenario] == 0) expected[r.scenario] = 0;
  }
  for (auto& [label, n] : expected)
    if (n == 0 && !have[label].empty()) n = *have[label].rbegin() + 1;
  std::ostringstream o;
  for (const auto& [label, n] : expected) {
    std::string list;
    int missing = 0;
    for (int k = 0; k < n; ++k)
      if (!have[label].count(k)) list += (missing++ ? ", " : "") + std::to_string(k);
    status.expected += std::max(n, static_cast<int>(have[label].size()));
    status.missing += missing;
    if (missing)
      o << "- **" << label << "**: " << missing << " of " << n
        << " trials missing (no record): " << list << "\n";
  }
  for (const trial::TrialRecord& r : recs)
    if (r.outcome == trial::Outcome::kError)
      o << "- **" << r.scenario << "** trial " << r.trial << " (seed " << r.seed
        << "): error: " << r.stop_reason << "\n";
  const std::string text = o.str();
  return text.empty() ? "" : "\n## Missing and errored trials\n\n" + text;
}

}  // namespace

int FolderStatus::exit_code() const {
  if (errors) return tool::kExitInternal;
  if (timeouts || missing || successes < expected) return tool::kExitFailed;
  return tool::kExitOk;
}

bool scan_any_records(const std::string& dir) {
  const fs::path trials_dir = fs::path(dir) / "trials";
  if (!fs::is_directory(trials_dir)) return false;
  for (const fs::directory_entry& scen : fs::directory_iterator(trials_dir))
    if (scen.is_directory())
      for (const fs::directory_entry& f : fs::directory_iterator(scen.path()))
        if (f.path().extension() == ".json") return true;
  return false;
}

FolderStatus summarize_dir(const std::string& dir, const std::vector<std::string>& order,
                           PendingPlots* pending) {
  const fs::path trials_dir = fs::path(dir) / "trials";
  if (!fs::is_directory(trials_dir))
    throw InputError(dir + ": no trials/ folder (not a results folder?)");
  std::vector<trial::PlotTrial> trials = read_trials(trials_dir);
  if (trials.empty()) throw InputError(dir + ": no trial records under trials/");
  auto rank = [&](const std::string& label) {
    const auto it = std::find(order.begin(), order.end(), label);
    return it == order.end() ? order.size() : static_cast<std::size_t>(it - order.begin());
  };
  std::sort(
      trials.begin(), trials.end(), [&](const trial::PlotTrial& a, const trial::PlotTrial& b) {
        const auto ka = std::make_tuple(rank(a.record.scenario), a.record.scenario, a.record.trial);
        const auto kb = std::make_tuple(rank(b.record.scenario), b.record.scenario, b.record.trial);
        return ka < kb;
      });

  std::vector<trial::TrialRecord> records;
  for (const trial::PlotTrial& t : trials) records.push_back(t.record);
  {
    std::string jsonl, csv = trial::records_csv_header() + '\n';
    for (const trial::TrialRecord& r : records) {
      jsonl += trial::record_to_json(r) + '\n';
      csv += trial::record_to_csv(r) + '\n';
    }
    trial::write_file_atomic((fs::path(dir) / "records.jsonl").string(), jsonl);
    trial::write_file_atomic((fs::path(dir) / "records.csv").string(), csv);
  }
  FolderStatus status;
  for (const trial::TrialRecord& r : records) {
    status.successes += r.outcome == trial::Outcome::kSuccess;
    status.timeouts += r.outcome == trial::Outcome::kTimeout;
    status.errors += r.outcome == trial::Outcome::kError;
  }
  const std::vector<trial::ScenarioSummary> sums = trial::summarise(records);
  std::string md = trial::summary_markdown(sums, "Experiment results");
  const std::string problems = missing_and_errors(dir, records, status);
  md += problems;
  const trial::PlotTool tool = trial::require_plot_tool();
  const std::vector<std::string> figures =
      trial::write_plot_data(trials, (fs::path(dir) / "plots").string());
  md += "\n## Plots\n\n";
  std::vector<std::string> pictures;
  for (const std::string& f : figures) pictures.push_back(f + ".png");
  for (const fs::directory_entry& f : fs::directory_iterator(fs::path(dir) / "plots"))
    if (f.path().filename().string().find("_timelapse.png") != std::string::npos)
      pictures.push_back(f.path().string());
  std::sort(pictures.begin(), pictures.end());
  for (const std::string& p : pictures) {
    const std::string rel = fs::relative(p, dir).string();
    const std::string svg = fs::path(rel).replace_extension(".svg").string();
    const bool vector = std::find(figures.begin(), figures.end(),
                                  fs::path(p).replace_extension("").string()) != figures.end();
    md += "- [" + rel + "](" + rel + ")" + (vector ? " ([SVG](" + svg + "))" : "") + "\n";
  }
  trial::write_file_atomic((fs::path(dir) / "summary.md").string(), md);
  trial::write_file_atomic((fs::path(dir) / "summary.csv").string(), trial::summary_csv(sums));
  std::printf("%s", md.substr(0, md.find("\n## Ground truth")).c_str());
  if (!problems.empty()) std::printf("%s", problems.c_str());
  const std::string plots_dir = (fs::path(dir) / "plots").string();
  if (pending) {
    pending->plots_dirs.push_back(plots_dir);
    pending->figures.insert(pending->figures.end(), figures.begin(), figures.end());
    pending->reports.push_back(dir);
    std::printf("\nwrote %s/summary.md, summary.csv, records.jsonl, records.csv\n", dir.c_str());
    return status;
  }
  trial::draw_plots(tool, {plots_dir}, figures);
  const std::string report = write_report(dir);
  std::printf(
      "\nwrote %s/summary.md, summary.csv, records.jsonl, records.csv, %zu figures (PNG and SVG) "
      "in %s/plots and %s\n",
      dir.c_str(), figures.size(), dir.c_str(), report.c_str());
  return status;
}

int cmd_summarize(const std::string& dir) {
  if (fs::exists(fs::path(dir) / "sweep.json")) return summarize_sweep(dir);
  return summarize_dir(dir, {}).exit_code();
}

int cmd_report(const std::string& dir) {
  if (!fs::is_directory(fs::path(dir) / "trials") && !fs::exists(fs::path(dir) / "sweep.json"))
    throw InputError(dir + ": not a results folder (no trials/ and no sweep.json)");
  std::printf("wrote %s\n", write_report(dir).c_str());
  return tool::kExitOk;
}

}  // namespace coop::cli
