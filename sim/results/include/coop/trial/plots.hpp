// The batch's figures: box-centroid paths (thesis Figs 30/32), robot paths (Fig 34), the
// final-distance histogram (Fig 31) and the sweep plots. C++ writes each figure's data as CSV
// under PLOTS_DIR/data/ (figures.csv names the figures); tools/plots/coop_plots.py draws them
// with matplotlib as PNG and SVG, one process per call however many figures.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/trial/record.hpp"

namespace coop::trial {

/// One trial's record with its trace (the trace may be empty if it could not be read).
struct PlotTrial {
  TrialRecord record;
  TrialTrace trace;
};

/// The colour of trial `i` of `n` in the path plots (the report's per-trial swatch uses it).
cv::Scalar trial_colour(std::size_t i, std::size_t n);

/// The interpreter and script that draw the figures.
struct PlotTool {
  std::string python;  ///< $COOP_PYTHON, else the one configured at build time (COOP_PYTHON)
  std::string script;  ///< $COOP_PLOT_SCRIPT, else found beside the installed or built coop
};

/// The plotting step cannot run: matplotlib (Debian python3-matplotlib) or the script is missing,
/// or the script failed. The message says which and what to install.
struct PlotToolError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Finds the plot tool and checks that matplotlib is importable, cheaply (no import: ≈ 30 ms),
/// so a missing package stops a batch before any trial runs. Throws PlotToolError.
PlotTool require_plot_tool();

/// Writes the data of every figure for each scenario into `plots_dir`/data (created if missing):
/// box paths, the final-distance histogram where there is a box metric, robot paths where the
/// robots search. Returns the figures' paths without extension (`plots_dir`/STEM).
std::vector<std::string> write_plot_data(const std::vector<PlotTrial>& trials,
                                         const std::string& plots_dir);

/// One line of a sweep plot: per point, mean, SD and success rate (NaN: nothing to draw).
struct SweepSeries {
  std::string name;
  std::vector<double> mean, sd, success_rate;
};

/// One sweep figure: a metric against the swept value. `x_values` are the points' numbers when
/// the swept value is numeric (drawn on a numeric axis), else empty (categories `x_texts`).
struct SweepFigure {
  std::string metric;  ///< a file-safe key: the figure is sweep_<metric>
  std::string title, x_label, y_label;
  std::vector<std::string> x_texts;
  std::vector<double> x_values;
  std::vector<SweepSeries> series;
};

/// Writes the sweep figures' data into `plots_dir`/data; returns their paths without extension.
std::vector<std::string> write_sweep_plot_data(const std::vector<SweepFigure>& figures,
                                               const std::string& plots_dir);

/// Runs the script once over every folder's data (PNG and SVG for each figure). Throws
/// PlotToolError when it fails or a figure it should have drawn is missing; returns the PNGs.
std::vector<std::string> draw_plots(const PlotTool& tool,
                                    const std::vector<std::string>& plots_dirs,
                                    const std::vector<std::string>& figures);

/// The PNG size every figure has (docs/experiments.md), pixels.
constexpr int kFigureWidthPx = 1000, kFigureHeightPx = 700;

}  // namespace coop::trial
