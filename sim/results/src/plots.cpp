#include "coop/trial/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "coop/observer/metrics.hpp"

namespace coop::trial {
namespace {

const cv::Scalar kBlack(0, 0, 0), kGrey(200, 200, 200), kWhite(255, 255, 255), kGreen(40, 170, 40),
    kBoxColour(60, 110, 170);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// A "nice" tick step (1, 2 or 5 × 10^k) giving about `target` intervals over `span`.
double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10.0 * mag;
}

std::string tick_label(double v, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

void centred_text(cv::Mat& img, const std::string& text, cv::Point centre, double scale,
                  int thickness = 1) {
  int base = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &base);
  cv::putText(img, text, cv::Point(centre.x - size.width / 2, centre.y + size.height / 2), kFont,
              scale, kBlack, thickness, cv::LINE_AA);
}

// Data → pixel mapping of one plot, with its frame, ticks and labels.
class Axes {
 public:
  Axes(cv::Mat& img, cv::Rect area, double x0, double x1, double y0, double y1)
      : img_(img), area_(area), x0_(x0), x1_(x1), y0_(y0), y1_(y1) {}

  cv::Point map(double x, double y) const {
    return cv::Point(static_cast<int>(std::lround(area_.x + (x - x0_) / (x1_ - x0_) * area_.width)),
                     static_cast<int>(std::lround(area_.y + area_.height -
                                                  (y - y0_) / (y1_ - y0_) * area_.height)));
  }

  /// `x_ticks` empty: nice ticks; `min_y_step`: e.g. 1 for counts.
  /// `tick_texts`, when given, label the x ticks instead of their values.
  void draw_frame(const std::string& title, const std::string& x_label, const std::string& y_label,
                  bool grid, std::vector<double> x_ticks = {}, double min_y_step = 0.0,
                  const std::vector<std::string>& tick_texts = {}) {
    double sx = nice_step(x1_ - x0_, 6);
    const double sy = std::max(min_y_step, nice_step(y1_ - y0_, 6));
    if (x_ticks.empty()) {
      for (double x = std::ceil(x0_ / sx - 1e-9) * sx; x <= x1_ + sx * 1e-6; x += sx)
        x_ticks.push_back(x);
    } else if (x_ticks.size() >= 2) {
      sx = nice_step(x_ticks[1] - x_ticks[0], 1) / 10.0;  // enough decimals for the given ticks
    }
    for (std::size_t i = 0; i < x_ticks.size(); ++i) {
      const cv::Point p = map(x_ticks[i], y0_);
      if (grid) cv::line(img_, p, map(x_ticks[i], y1_), kGrey, 1);
      cv::line(img_, p, p + cv::Point(0, 6), kBlack, 1);
      centred_text(img_, i < tick_texts.size() ? tick_texts[i] : tick_label(x_ticks[i], sx),
                   p + cv::Point(0, 20), 0.45);
    }
    for (double y = std::ceil(y0_ / sy - 1e-9) * sy; y <= y1_ + sy * 1e-6; y += sy) {
      const cv::Point p = map(x0_, y);
      if (grid) cv::line(img_, p, map(x1_, y), kGrey, 1);
      cv::line(img_, p, p - cv::Point(6, 0), kBlack, 1);
      const std::string label = tick_label(y, sy);
      int base = 0;
      const cv::Size size = cv::getTextSize(label, kFont, 0.45, 1, &base);
      cv::putText(img_, label, p - cv::Point(10 + size.width, -size.height / 2), kFont, 0.45,
                  kBlack, 1, cv::LINE_AA);
    }
    cv::rectangle(img_, area_, kBlack, 1);
    centred_text(img_, title, cv::Point(area_.x + area_.width / 2, area_.y - 22), 0.6, 1);
    centred_text(img_, x_label, cv::Point(area_.x + area_.width / 2, area_.y + area_.height + 45),
                 0.5);
    // Vertical y label: draw on a strip and rotate it.
    int base = 0;
    const cv::Size size = cv::getTextSize(y_label, kFont, 0.5, 1, &base);
    cv::Mat strip(size.height + base + 6, size.width + 6, CV_8UC3, kWhite);
    cv::putText(strip, y_label, cv::Point(3, size.height + 3), kFont, 0.5, kBlack, 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x = std::max(0, area_.x - 75),
              y = std::max(0, area_.y + area_.height / 2 - rotated.rows / 2);
    if (x + rotated.cols <= img_.cols && y + rotated.rows <= img_.rows)
      rotated.copyTo(img_(cv::Rect(x, y, rotated.cols, rotated.rows)));
  }

 private:
  cv::Mat& img_;
  cv::Rect area_;
  double x0_, x1_, y0_, y1_;
};

}  // namespace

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

void draw_rect(cv::Mat& img, const Axes& ax, const sim::Pose2& pose, double sx, double sy,
               cv::Scalar colour, bool fill) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  std::vector<cv::Point> pts;
  for (const auto& [dx, dy] :
       {std::pair{sx / 2, sy / 2}, {-sx / 2, sy / 2}, {-sx / 2, -sy / 2}, {sx / 2, -sy / 2}})
    pts.push_back(ax.map(pose.x + c * dx - s * dy, pose.y + s * dx + c * dy));
  if (fill)
    cv::fillConvexPoly(img, pts, colour, cv::LINE_AA);
  else
    cv::polylines(img, pts, true, colour, 1, cv::LINE_AA);
}

struct ArenaPlot {
  cv::Mat img;
  Axes axes;
};

// A white canvas with the arena (floor metres) at equal scale in x and y.
ArenaPlot arena_canvas(const TrialRecord& ref, const std::string& title) {
  double w = ref.arena_size.x, l = ref.arena_size.y;
  if (!(w > 0) || !(l > 0)) w = l = 4.0;
  const double px_per_m = std::min(900.0 / w, 700.0 / l);
  const int aw = static_cast<int>(w * px_per_m), al = static_cast<int>(l * px_per_m);
  const int left = 95, top = 50, right = 30, bottom = 90;
  cv::Mat img(top + al + bottom, left + aw + right, CV_8UC3, kWhite);
  Axes ax(img, cv::Rect(left, top, aw, al), 0.0, w, 0.0, l);
  ax.draw_frame(title, "x (m)", "y (m)", true);
  return ArenaPlot{img, ax};
}

}  // namespace

cv::Mat plot_box_paths(const std::vector<PlotTrial>& trials, const std::string& title) {
  if (trials.empty()) throw std::invalid_argument("plot_box_paths: no trials");
  ArenaPlot p = arena_canvas(trials.front().record, title);
  std::map<std::pair<long, long>, bool> goals_drawn;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const TrialRecord& r = trials[i].record;
    const cv::Scalar colour = trial_colour(i, trials.size());
    draw_rect(p.img, p.axes, r.start_box, r.box_size.x, r.box_size.y, cv::Scalar(170, 170, 170),
              false);
    const auto key =
        std::make_pair(std::lround(r.start_goal.x * 1000), std::lround(r.start_goal.y * 1000));
    if (!goals_drawn[key]) {
      draw_rect(p.img, p.axes, r.start_goal, r.goal_size.x, r.goal_size.y, kGreen, true);
      goals_drawn[key] = true;
    }
    std::vector<cv::Point> path;
    for (const TraceSample& s : trials[i].trace.samples)
      path.push_back(p.axes.map(s.box.x, s.box.y));
    if (path.size() >= 2) cv::polylines(p.img, path, false, colour, 2, cv::LINE_AA);
    if (!path.empty()) {
      cv::circle(p.img, path.front(), 4, colour, cv::FILLED, cv::LINE_AA);
      const bool ok = r.outcome == Outcome::kSuccess;
      cv::drawMarker(p.img, path.back(), ok ? colour : cv::Scalar(0, 0, 220),
                     ok ? cv::MARKER_DIAMOND : cv::MARKER_CROSS, 10, 2, cv::LINE_AA);
    }
  }
  cv::putText(p.img, "dot: start, diamond: end (red cross: failed), grey: start box, green: goal",
              cv::Point(95, p.img.rows - 10), kFont, 0.42, kBlack, 1, cv::LINE_AA);
  return p.img;
}

cv::Mat plot_robot_paths(const std::vector<PlotTrial>& trials, const std::string& title) {
  if (trials.empty()) throw std::invalid_argument("plot_robot_paths: no trials");
  ArenaPlot p = arena_canvas(trials.front().record, title);
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const TrialRecord& r = trials[i].record;
    const cv::Scalar colour = trial_colour(i, trials.size());
    draw_rect(p.img, p.axes, r.start_box, r.box_size.x, r.box_size.y, kBoxColour, false);
    draw_rect(p.img, p.axes, r.start_goal, r.goal_size.x, r.goal_size.y, kGreen, true);
    const auto& samples = trials[i].trace.samples;
    const std::size_t n_robots = samples.empty() ? 0 : samples.front().robots.size();
    for (std::size_t k = 0; k < n_robots; ++k) {
      std::vector<cv::Point> path;
      for (const TraceSample& s : samples)
        if (k < s.robots.size()) path.push_back(p.axes.map(s.robots[k].x, s.robots[k].y));
      if (path.size() >= 2) cv::polylines(p.img, path, false, colour, 1, cv::LINE_AA);
      if (!path.empty()) {
        cv::circle(p.img, path.front(), 4, colour, cv::FILLED, cv::LINE_AA);
        cv::drawMarker(p.img, path.back(), colour, cv::MARKER_CROSS, 10, 2, cv::LINE_AA);
      }
    }
  }
  cv::putText(p.img, "dot: robot start, cross: robot end, outline: box at start, green: goal",
              cv::Point(95, p.img.rows - 10), kFont, 0.42, kBlack, 1, cv::LINE_AA);
  return p.img;
}

cv::Mat plot_histogram(const std::vector<double>& values, int bins, const std::string& title,
                       const std::string& x_label) {
  if (bins < 1) throw std::invalid_argument("plot_histogram: bins must be ≥ 1");
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  double lo = v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
  double hi = v.empty() ? 1.0 : *std::max_element(v.begin(), v.end());
  if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
  const std::vector<int> counts = observer::histogram(v, bins, lo, hi);
  const int max_count = std::max(1, *std::max_element(counts.begin(), counts.end()));
  const int left = 95, top = 50, w = 640, h = 380;
  cv::Mat img(top + h + 70, left + w + 30, CV_8UC3, kWhite);
  const double y_top = max_count + std::max(1.0, std::ceil(max_count * 0.1));
  Axes ax(img, cv::Rect(left, top, w, h), lo, hi, 0.0, y_top);
  std::vector<double> edges;
  for (int b = 0; b <= bins; ++b) edges.push_back(lo + (hi - lo) * b / bins);
  ax.draw_frame(title, x_label, "trials", false, edges, 1.0);
  for (int b = 0; b < bins; ++b) {
    const double x0 = lo + (hi - lo) * b / bins, x1 = lo + (hi - lo) * (b + 1) / bins;
    const int c = counts[static_cast<std::size_t>(b)];
    if (c > 0) {
      cv::rectangle(img, ax.map(x0, 0) + cv::Point(1, 0), ax.map(x1, c) - cv::Point(1, 0),
                    cv::Scalar(180, 120, 50), cv::FILLED);
      cv::rectangle(img, ax.map(x0, 0) + cv::Point(1, 0), ax.map(x1, c) - cv::Point(1, 0), kBlack,
                    1);
    }
    centred_text(img, std::to_string(c), ax.map((x0 + x1) / 2, c) - cv::Point(0, 10), 0.45);
  }
  char note[64];
  std::snprintf(note, sizeof note, "%zu trials, %d bins", v.size(), bins);
  cv::putText(img, note, cv::Point(left + w - 150, top + 18), kFont, 0.45, kBlack, 1, cv::LINE_AA);
  return img;
}

cv::Mat plot_sweep(const std::vector<std::string>& points, const std::vector<SweepSeries>& series,
                   const std::string& title, const std::string& x_label,
                   const std::string& y_label) {
  if (points.empty()) throw std::invalid_argument("plot_sweep: no points");
  double lo = kNaN, hi = kNaN;
  for (const SweepSeries& s : series)
    for (std::size_t i = 0; i < s.mean.size(); ++i) {
      const double sd = i < s.sd.size() && std::isfinite(s.sd[i]) ? s.sd[i] : 0.0;
      if (!std::isfinite(s.mean[i])) continue;
      lo = std::isnan(lo) ? s.mean[i] - sd : std::min(lo, s.mean[i] - sd);
      hi = std::isnan(hi) ? s.mean[i] + sd : std::max(hi, s.mean[i] + sd);
    }
  if (std::isnan(lo)) lo = 0.0, hi = 1.0;
  if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
  const double pad = 0.12 * (hi - lo);
  const int left = 95, top = 50, w = 640, h = 380;
  cv::Mat img(top + h + 115, left + w + 30, CV_8UC3, kWhite);
  const double n = static_cast<double>(points.size());
  Axes ax(img, cv::Rect(left, top, w, h), -0.5, n - 0.5, lo - pad, hi + 2 * pad);
  std::vector<double> ticks;
  for (std::size_t i = 0; i < points.size(); ++i) ticks.push_back(static_cast<double>(i));
  ax.draw_frame(title, x_label, y_label, true, ticks, 0.0, points);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const SweepSeries& s = series[k];
    const cv::Scalar colour = trial_colour(k, series.size());
    // Series side by side around each point, so their bars do not hide each other.
    const double dx =
        series.size() > 1
            ? 0.25 * (static_cast<double>(k) / static_cast<double>(series.size() - 1) - 0.5)
            : 0.0;
    std::vector<cv::Point> line;
    for (std::size_t i = 0; i < s.mean.size() && i < points.size(); ++i) {
      if (!std::isfinite(s.mean[i])) continue;
      const double x = static_cast<double>(i) + dx;
      const cv::Point c = ax.map(x, s.mean[i]);
      line.push_back(c);
      if (i < s.sd.size() && std::isfinite(s.sd[i])) {
        const cv::Point a = ax.map(x, s.mean[i] - s.sd[i]), b = ax.map(x, s.mean[i] + s.sd[i]);
        cv::line(img, a, b, colour, 2, cv::LINE_AA);
        cv::line(img, a - cv::Point(5, 0), a + cv::Point(5, 0), colour, 2, cv::LINE_AA);
        cv::line(img, b - cv::Point(5, 0), b + cv::Point(5, 0), colour, 2, cv::LINE_AA);
      }
      cv::circle(img, c, 5, colour, cv::FILLED, cv::LINE_AA);
      if (i < s.success_rate.size() && std::isfinite(s.success_rate[i])) {
        char rate[32];
        std::snprintf(rate, sizeof rate, "%.0f%%", 100.0 * s.success_rate[i]);
        cv::putText(img, rate, c + cv::Point(8, -8), kFont, 0.42, colour, 1, cv::LINE_AA);
      }
    }
    if (line.size() >= 2) cv::polylines(img, line, false, colour, 1, cv::LINE_AA);
    cv::putText(img, s.name, cv::Point(left + 10 + 170 * static_cast<int>(k), top + h + 78), kFont,
                0.45, colour, 1, cv::LINE_AA);
  }
  cv::putText(img, "mean +- SD over successful trials; % = success rate",
              cv::Point(left, top + h + 103), kFont, 0.4, kBlack, 1, cv::LINE_AA);
  return img;
}

std::vector<std::string> write_plots(const std::vector<PlotTrial>& trials,
                                     const std::string& plots_dir) {
  std::filesystem::create_directories(plots_dir);
  std::vector<std::string> order;
  std::map<std::string, std::vector<PlotTrial>> groups;
  for (const PlotTrial& t : trials) {
    if (!groups.count(t.record.scenario)) order.push_back(t.record.scenario);
    if (t.record.outcome != Outcome::kError) groups[t.record.scenario].push_back(t);
  }
  std::vector<std::string> written;
  auto save = [&](const std::string& name, const cv::Mat& img) {
    const std::string path = plots_dir + "/" + name;
    if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": cannot write PNG");
    written.push_back(path);
  };
  for (const std::string& name : order) {
    const std::vector<PlotTrial>& g = groups[name];
    if (g.empty()) continue;
    const std::string stem = safe_file_name(name);
    save(stem + "_box_paths.png",
         plot_box_paths(g, name + ": box centroid paths (" + std::to_string(g.size()) +
                               " trials, ground truth)"));
    std::vector<double> final_mm;
    // Successful trials, as the summary table (a timed-out box far away would squash the bins).
    for (const PlotTrial& t : g)
      if (t.record.outcome == Outcome::kSuccess)
        final_mm.push_back(t.record.observer.final_distance_mm);
    // Exp E has no box metrics (the box does not move): no histogram.
    if (std::any_of(final_mm.begin(), final_mm.end(), [](double v) { return std::isfinite(v); }))
      save(stem + "_final_distance_hist.png",
           plot_histogram(final_mm, 8,
                          name + ": final distance from goal (Observer, successful trials)",
                          "final distance (mm)"));
    // Robot paths matter where the robots move on their own (Exp E); docked starts give
    // the same picture as the box paths.
    bool searching = false;
    for (const PlotTrial& t : g)
      searching =
          searching || t.record.time_share[static_cast<std::size_t>(BehaviorState::kSearch)] > 0.0;
    if (searching) save(stem + "_robot_paths.png", plot_robot_paths(g, name + ": robot paths"));
  }
  return written;
}

}  // namespace coop::trial
