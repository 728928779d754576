#include "coop/trial/plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include <opencv2/imgproc.hpp>

extern char** environ;

namespace coop::trial {

namespace fs = std::filesystem;

cv::Scalar trial_colour(std::size_t i, std::size_t n) {
  // Hues spread over the wheel, darkened so thin lines read on white.
  cv::Mat hsv(1, 1, CV_8UC3,
              cv::Scalar(static_cast<double>(i * 160 / std::max<std::size_t>(1, n)), 220, 190));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

namespace {

// The script's exit code when matplotlib cannot be imported (coop_plots.py MISSING_EXIT).
constexpr int kMissingMatplotlib = 3;
const char kPackage[] = "python3-matplotlib";

std::string hex_colour(const cv::Scalar& bgr) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(bgr[2]),
                static_cast<int>(bgr[1]), static_cast<int>(bgr[0]));
  return buf;
}

// A CSV cell: quoted when it holds a comma, quote or line break (RFC 4180).
std::string cell(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}

std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string row(std::initializer_list<std::string> cells) {
  std::string out;
  for (const std::string& c : cells) out += (out.empty() ? "" : ",") + c;
  return out + '\n';
}

const char kFiguresHeader[] = "kind,out,title,trials,paths,column,x_label,y_label,unit\n";

struct Figure {
  std::string kind, out, title, trials, paths, column, x_label, y_label, unit;
  std::string csv() const {
    return row({kind, cell(out), cell(title), cell(trials), cell(paths), column, cell(x_label),
                cell(y_label), cell(unit)});
  }
};

// The script redraws a figure only when its data files are newer than it: unchanged data keeps
// its file (and time), so a resumed batch that ran nothing new draws nothing.
void write_data(const fs::path& path, const std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (in && std::string(std::istreambuf_iterator<char>(in), {}) == text) return;
  write_file_atomic(path.string(), text);
}

void write_figures(const fs::path& data, const std::vector<Figure>& figures) {
  std::string text = kFiguresHeader;
  for (const Figure& f : figures) text += f.csv();
  write_data(data / "figures.csv", text);
}

std::string trials_csv(const std::vector<PlotTrial>& g) {
  std::string text =
      "trial,seed,outcome,colour,final_distance_mm,arena_w_m,arena_l_m,box_x_m,box_y_m,"
      "box_theta_rad,box_size_x_m,box_size_y_m,goal_x_m,goal_y_m,goal_theta_rad,goal_size_x_m,"
      "goal_size_y_m\n";
  for (std::size_t i = 0; i < g.size(); ++i) {
    const TrialRecord& r = g[i].record;
    text += row({std::to_string(r.trial), std::to_string(r.seed), to_string(r.outcome),
                 hex_colour(trial_colour(i, g.size())), cell(r.observer.final_distance_mm),
                 cell(r.arena_size.x), cell(r.arena_size.y), cell(r.start_box.x),
                 cell(r.start_box.y), cell(r.start_box.theta), cell(r.box_size.x),
                 cell(r.box_size.y), cell(r.start_goal.x), cell(r.start_goal.y),
                 cell(r.start_goal.theta), cell(r.goal_size.x), cell(r.goal_size.y)});
  }
  return text;
}

// Keeps a path's samples at least this far apart: a 150 s trial at the camera rate has
// thousands, which would make the SVG megabytes without changing the picture.
constexpr double kPathStepM = 0.003;

void add_path(std::string& text, int trial, const std::string& body,
              const std::vector<std::pair<double, sim::Vec2>>& samples) {
  sim::Vec2 last{kNaN, kNaN};
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& [t, p] = samples[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const bool keep = !std::isfinite(last.x) || i + 1 == samples.size() ||
                      std::hypot(p.x - last.x, p.y - last.y) >= kPathStepM;
    if (!keep) continue;
    last = p;
    text += row({std::to_string(trial), body, cell(t), cell(p.x), cell(p.y)});
  }
}

std::string paths_csv(const std::vector<PlotTrial>& g) {
  std::string text = "trial,body,t_s,x_m,y_m\n";
  for (const PlotTrial& t : g) {
    const auto& samples = t.trace.samples;
    std::vector<std::pair<double, sim::Vec2>> path;
    for (const TraceSample& s : samples) path.push_back({s.time_s, sim::Vec2{s.box.x, s.box.y}});
    add_path(text, t.record.trial, "box", path);
    const std::size_t n_robots = samples.empty() ? 0 : samples.front().robots.size();
    for (std::size_t k = 0; k < n_robots; ++k) {
      path.clear();
      for (const TraceSample& s : samples)
        if (k < s.robots.size()) path.push_back({s.time_s, {s.robots[k].x, s.robots[k].y}});
      add_path(text, t.record.trial, "robot" + std::to_string(k), path);
    }
  }
  return text;
}

fs::path exe_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// Where the script is looked for: $COOP_PLOT_SCRIPT; beside an installed coop
// (PREFIX/bin/coop → PREFIX/share/coop-transport/); the source tree of this build.
std::vector<fs::path> script_candidates() {
  if (const char* env = std::getenv("COOP_PLOT_SCRIPT"); env && *env) return {env};
  std::vector<fs::path> out;
  const fs::path dir = exe_dir();
  if (!dir.empty()) out.push_back(dir.parent_path() / "share" / "coop-transport" / "coop_plots.py");
  out.push_back(COOP_PLOT_SCRIPT_SOURCE);
  return out;
}

// Runs `args` with stdout to /dev/null; returns its exit code (127: could not start it).
int run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string missing_matplotlib(const std::string& python) {
  return "the plots need matplotlib, which " + python +
         " cannot import: install the Debian package " + kPackage +
         " (tools/install-deps.sh), or point COOP_PYTHON at an interpreter that has it";
}

}  // namespace

PlotTool require_plot_tool() {
  PlotTool tool;
  const char* python = std::getenv("COOP_PYTHON");
  tool.python = python && *python ? python : COOP_PYTHON_DEFAULT;
  std::string looked;
  for (const fs::path& p : script_candidates()) {
    if (fs::is_regular_file(p)) {
      tool.script = p.string();
      break;
    }
    looked += (looked.empty() ? "" : ", ") + p.string();
  }
  if (tool.script.empty())
    throw PlotToolError("the plotting script coop_plots.py is missing (looked at " + looked +
                        "; set COOP_PLOT_SCRIPT to its path)");
  // find_spec, not import: the check must not cost the second matplotlib's import takes.
  const int rc = run({tool.python, "-c",
                      "import importlib.util, sys; "
                      "sys.exit(0 if importlib.util.find_spec('matplotlib') else 3)"});
  if (rc == 127) throw PlotToolError("cannot run " + tool.python + " (set COOP_PYTHON)");
  if (rc != 0) throw PlotToolError(missing_matplotlib(tool.python));
  return tool;
}

std::vector<std::string> write_plot_data(const std::vector<PlotTrial>& trials,
                                         const std::string& plots_dir) {
  const fs::path data = fs::path(plots_dir) / "data";
  fs::create_directories(data);
  std::vector<std::string> order;
  std::map<std::string, std::vector<PlotTrial>> groups;
  for (const PlotTrial& t : trials) {
    if (!groups.count(t.record.scenario)) order.push_back(t.record.scenario);
    if (t.record.outcome != Outcome::kError) groups[t.record.scenario].push_back(t);
  }
  std::vector<Figure> figures;
  for (const std::string& name : order) {
    const std::vector<PlotTrial>& g = groups[name];
    if (g.empty()) continue;
    const std::string stem = safe_file_name(name);
    write_data(data / (stem + "_trials.csv"), trials_csv(g));
    write_data(data / (stem + "_paths.csv"), paths_csv(g));
    const std::string trials_file = stem + "_trials.csv", paths_file = stem + "_paths.csv";
    figures.push_back(
        {"box_paths", stem + "_box_paths",
         name + ": box centroid paths (" + std::to_string(g.size()) + " trials, ground truth)",
         trials_file, paths_file, "", "x (m)", "y (m)", "m"});
    // Successful trials, as the summary table; Exp E has no box metrics: no histogram.
    const bool box_metric = std::any_of(g.begin(), g.end(), [](const PlotTrial& t) {
      return t.record.outcome == Outcome::kSuccess &&
             std::isfinite(t.record.observer.final_distance_mm);
    });
    if (box_metric)
      figures.push_back({"histogram", stem + "_final_distance_hist",
                         name + ": final distance from goal (Observer, successful trials)",
                         trials_file, "", "final_distance_mm", "final distance from goal (mm)",
                         "trials (count)", "mm"});
    // Robot paths matter where the robots move on their own (Exp E); docked starts give
    // the same picture as the box paths.
    const bool searching = std::any_of(g.begin(), g.end(), [](const PlotTrial& t) {
      return t.record.time_share[static_cast<std::size_t>(BehaviorState::kSearch)] > 0.0;
    });
    if (searching)
      figures.push_back({"robot_paths", stem + "_robot_paths", name + ": robot paths", trials_file,
                         paths_file, "", "x (m)", "y (m)", "m"});
  }
  write_figures(data, figures);
  std::vector<std::string> out;
  for (const Figure& f : figures) out.push_back((fs::path(plots_dir) / f.out).string());
  return out;
}

std::vector<std::string> write_sweep_plot_data(const std::vector<SweepFigure>& figures,
                                               const std::string& plots_dir) {
  const fs::path data = fs::path(plots_dir) / "data";
  fs::create_directories(data);
  std::string points = "metric,series,x_text,x_value,mean,sd,success_rate\n";
  std::vector<Figure> specs;
  std::vector<std::string> out;
  for (const SweepFigure& f : figures) {
    for (const SweepSeries& s : f.series)
      for (std::size_t i = 0; i < f.x_texts.size(); ++i) {
        auto at = [&](const std::vector<double>& v) { return i < v.size() ? v[i] : kNaN; };
        points += row({f.metric, cell(s.name), cell(f.x_texts[i]),
                       f.x_values.size() == f.x_texts.size() ? cell(f.x_values[i]) : "",
                       cell(at(s.mean)), cell(at(s.sd)), cell(at(s.success_rate))});
      }
    specs.push_back({"sweep", "sweep_" + f.metric, f.title, "", "sweep_points.csv", f.metric,
                     f.x_label, f.y_label, ""});
    out.push_back((fs::path(plots_dir) / ("sweep_" + f.metric)).string());
  }
  write_data(data / "sweep_points.csv", points);
  write_figures(data, specs);
  return out;
}

std::vector<std::string> draw_plots(const PlotTool& tool,
                                    const std::vector<std::string>& plots_dirs,
                                    const std::vector<std::string>& figures) {
  if (plots_dirs.empty()) return {};
  std::vector<std::string> args = {tool.python, tool.script};
  args.insert(args.end(), plots_dirs.begin(), plots_dirs.end());
  const int rc = run(args);
  if (rc == kMissingMatplotlib) throw PlotToolError(missing_matplotlib(tool.python));
  if (rc != 0)
    throw PlotToolError(tool.script + " failed (exit " + std::to_string(rc) + ") on " +
                        plots_dirs.front() + (plots_dirs.size() > 1 ? " and others" : ""));
  std::vector<std::string> pngs;
  for (const std::string& f : figures) {
    for (const char* ext : {".png", ".svg"})
      if (!fs::is_regular_file(f + ext))
        throw PlotToolError(tool.script + " did not write " + f + ext);
    pngs.push_back(f + ".png");
  }
  return pngs;
}

}  // namespace coop::trial
