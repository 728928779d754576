// `coop summarize`: gathers a results folder's per-trial records and traces into the merged
// records, the summary tables and the plots.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli.hpp"
#include "coop/trial/plots.hpp"
#include "coop/trial/summary.hpp"
#include "coop/trial/trial.hpp"

namespace coop::cli {

namespace fs = std::filesystem;

// Scenarios in `order` first (as given to batch), the others alphabetically; trials by index.
int summarize_dir(const std::string& dir, const std::vector<std::string>& order) {
  const fs::path trials_dir = fs::path(dir) / "trials";
  if (!fs::is_directory(trials_dir))
    throw std::runtime_error(dir + ": no trials/ folder (not a results folder?)");
  std::vector<trial::PlotTrial> trials;
  for (const fs::directory_entry& scen : fs::directory_iterator(trials_dir)) {
    if (!scen.is_directory()) continue;
    for (const fs::directory_entry& f : fs::directory_iterator(scen.path())) {
      const std::string name = f.path().filename().string();
      if (f.path().extension() != ".json" || name.rfind("trial_", 0) != 0) continue;
      for (trial::TrialRecord& r : trial::read_records_jsonl(f.path().string())) {
        trial::PlotTrial t{r, {}};
        const fs::path trace = f.path().parent_path() / (f.path().stem().string() + "_trace.csv");
        if (r.outcome != trial::Outcome::kError && fs::exists(trace))
          t.trace = trial::read_trace_csv(trace.string());
        trials.push_back(std::move(t));
      }
    }
  }
  if (trials.empty()) throw std::runtime_error(dir + ": no trial records under trials/");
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
    std::ofstream jsonl(fs::path(dir) / "records.jsonl"), csv(fs::path(dir) / "records.csv");
    csv << trial::records_csv_header() << '\n';
    for (const trial::TrialRecord& r : records) {
      jsonl << trial::record_to_json(r) << '\n';
      csv << trial::record_to_csv(r) << '\n';
    }
    if (!jsonl || !csv)
      throw std::runtime_error(dir + ": cannot write records.jsonl / records.csv");
  }
  const std::vector<trial::ScenarioSummary> sums = trial::summarise(records);
  std::string md = trial::summary_markdown(sums, "Experiment results");
  const std::vector<std::string> plots =
      trial::write_plots(trials, (fs::path(dir) / "plots").string());
  md += "\n## Plots\n\n";
  std::vector<std::string> pictures = plots;
  for (const fs::directory_entry& f : fs::directory_iterator(fs::path(dir) / "plots"))
    if (f.path().filename().string().find("_timelapse.png") != std::string::npos)
      pictures.push_back(f.path().string());
  std::sort(pictures.begin(), pictures.end());
  for (const std::string& p : pictures) {
    const std::string rel = fs::relative(p, dir).string();
    md += "- [" + rel + "](" + rel + ")\n";
  }
  {
    std::ofstream f(fs::path(dir) / "summary.md");
    f << md;
    std::ofstream c(fs::path(dir) / "summary.csv");
    c << trial::summary_csv(sums);
    if (!f || !c) throw std::runtime_error(dir + ": cannot write summary.md / summary.csv");
  }
  std::printf("%s", md.substr(0, md.find("\n## Ground truth")).c_str());
  std::printf(
      "\nwrote %s/summary.md, summary.csv, records.jsonl, records.csv and %zu plots in %s/plots\n",
      dir.c_str(), plots.size(), dir.c_str());
  return 0;
}

int cmd_summarize(const std::string& dir) {
  return summarize_dir(dir, {});
}

}  // namespace coop::cli
